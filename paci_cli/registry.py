"""Plugin registries: one per family (techniques, behaviours, controllers, robots, backends).

A new kind is one new module that registers itself; the registry feeds the task-file unions,
``paci kinds``, telemetry and the did-you-mean hints. Another package adds a kind without
touching paci through an entry point of the family's group (``paci.controllers``,
``paci.behaviors``, …), ``name = "package.module:Object"``, read the first time the registry is
used; an entry point that fails to load is reported by :attr:`Registry.failures`, never
breaking the other commands.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from importlib.metadata import entry_points
from typing import Generic, TypeVar

T = TypeVar("T")


@dataclass(frozen=True, slots=True)
class Entry(Generic[T]):
    """One registered kind: its name, the object behind it and a one-line description."""

    kind: str
    value: T
    doc: str


class Registry(Generic[T]):
    """An ordered name → object table of one plugin family.

    Args:
        family: the family's name (``controller``, ``behavior``, …).
        group: the entry-point group other packages add kinds through, or ``None``.
        accept: checks a loaded plugin (its name and object); returns why it is refused, or
            ``None`` when it is fine.
    """

    def __init__(
        self,
        family: str,
        group: str | None = None,
        accept: Callable[[str, T], str | None] | None = None,
    ) -> None:
        self.family = family
        self.group = group
        self.accept = accept
        self._entries: dict[str, Entry[T]] = {}
        self._discovered = group is None
        self.failures: dict[str, str] = {}
        """Entry points that could not be loaded or were refused: name → why."""

    def register(self, kind: str, value: T, doc: str) -> T:
        """Add a kind; registering the same name twice is a programming error."""
        if kind in self._entries:
            raise ValueError(f"{self.family} {kind!r} registered twice")
        self._entries[kind] = Entry(
            kind, value, (doc.strip() or "(no description)").splitlines()[0]
        )
        return value

    def _discover(self) -> None:
        if self._discovered:
            return
        self._discovered = True  # before loading: a plugin may use this registry itself
        for point in entry_points(group=self.group or ""):
            if point.name in self._entries:
                self.failures[point.name] = f"{self.family} {point.name!r} exists already"
                continue
            try:
                value = point.load()
            except Exception as exc:  # a broken plugin must not break paci
                self.failures[point.name] = f"{point.value} failed to load: {exc}"
                continue
            refused = self.accept(point.name, value) if self.accept is not None else None
            if refused is not None:
                self.failures[point.name] = refused
                continue
            self.register(point.name, value, getattr(value, "__doc__", None) or "")

    def get(self, kind: str) -> T:
        """Return the object registered as ``kind``; KeyError if absent."""
        self._discover()
        return self._entries[kind].value

    def __contains__(self, kind: object) -> bool:
        self._discover()
        return kind in self._entries

    def __iter__(self) -> Iterator[Entry[T]]:
        self._discover()
        return iter(list(self._entries.values()))

    def kinds(self) -> list[str]:
        """Every registered name, in registration order."""
        self._discover()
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
