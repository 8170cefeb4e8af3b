"""Plugin registries: one per family (techniques, behaviours, controllers, robots, backends).

A new kind is one new module that registers itself; the registry feeds the task-file unions,
``paci kinds`` and the did-you-mean hints.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Generic, TypeVar

T = TypeVar("T")


@dataclass(frozen=True, slots=True)
class Entry(Generic[T]):
    """One registered kind: its name, the object behind it and a one-line description."""

    kind: str
    value: T
    doc: str


class Registry(Generic[T]):
    """An ordered name → object table of one plugin family."""

    def __init__(self, family: str) -> None:
        self.family = family
        self._entries: dict[str, Entry[T]] = {}

    def register(self, kind: str, value: T, doc: str) -> T:
        """Add a kind; registering the same name twice is a programming error."""
        if kind in self._entries:
            raise ValueError(f"{self.family} {kind!r} registered twice")
        self._entries[kind] = Entry(kind, value, doc.strip().splitlines()[0])
        return value

    def get(self, kind: str) -> T:
        """Return the object registered as ``kind``; KeyError if absent."""
        return self._entries[kind].value

    def __contains__(self, kind: object) -> bool:
        return kind in self._entries

    def __iter__(self) -> Iterator[Entry[T]]:
        return iter(self._entries.values())

    def kinds(self) -> list[str]:
        """Every registered name, in registration order."""
        return list(self._entries)

    def suggest(self, name: str) -> str | None:
        """Return the closest registered name to ``name`` (for ``did you mean``), if any."""
        return did_you_mean(name, self.kinds())


def did_you_mean(name: str, choices: list[str]) -> str | None:
    """Return the choice closest to ``name``, or ``None`` when nothing is close."""
    lowered = {c.lower(): c for c in choices}
    if name.lower() in lowered:
        return lowered[name.lower()]
    match = difflib.get_close_matches(name, choices, n=1, cutoff=0.6)
    if match:
        return match[0]
    match = difflib.get_close_matches(name.lower(), list(lowered), n=1, cutoff=0.6)
    return lowered[match[0]] if match else None
