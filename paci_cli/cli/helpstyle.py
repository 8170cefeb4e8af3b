"""How ``paci --help`` looks: plain text with units kept, value types in words, flags bare.

Typer's rich help parses help texts as rich markup, which swallows bracketed units such as
``[m]`` or ``[s]``; paci's help is plain (click-style) text instead, for every command, so
units show literally and the help reads the same in a terminal, a pipe and a CI log. Typer
also labels values with Python types (``<bool>``, ``<list[Path]>``); here flags show no
type and values show a word (``PATH``, ``NUMBER``, ``INTEGER``, ``TEXT``, or the choices).
"""

from __future__ import annotations

from typing import Any

from typer.core import TyperArgument, TyperGroup, TyperOption

_WORDS = {
    "path": "PATH",
    "file": "FILE",
    "directory": "DIR",
    "float": "NUMBER",
    "float range": "NUMBER",
    "int": "INTEGER",
    "int range": "INTEGER",
    "str": "TEXT",
    "bool": "",
}


def type_word(label: str) -> str:
    """The word for typer's type label (``<float range>`` → ``NUMBER``, ``<bool>`` → ``''``)."""
    inner = label.strip()
    if inner.startswith("<") and inner.endswith(">"):
        inner = inner[1:-1]
    repeated = inner.startswith("list[") and inner.endswith("]")
    if repeated:
        inner = inner[5:-1]
    word = inner if "|" in inner else _WORDS.get(inner.lower(), inner.upper())
    return f"{word}..." if repeated and word else word


class _WordedOption(TyperOption):
    def display_type_rich(self, ctx: Any) -> str | None:
        if self.is_flag or self.count:
            return None
        if self.metavar is not None:
            return self.metavar
        word = type_word(str(self.display_type(ctx))).removesuffix("...")
        return f"{word} (repeatable)" if self.multiple else word


class _WordedArgument(TyperArgument):
    def display_type_rich(self, ctx: Any) -> str | None:
        return None  # the name column says it: TASK, RUN_DIR...

    def _rich_display_name(self) -> str:
        return self.display_name_raw + ("..." if self.nargs != 1 else "")

    def _usage_display_name(self) -> str:
        name = self.display_name_raw if self.required else f"[{self.display_name_raw}]"
        return name + ("..." if self.nargs != 1 else "")

    @property
    def display_name_raw(self) -> str:
        if self.metavar is not None:
            return self.metavar
        return (self.name or "").upper()


def polish(command: Any) -> None:
    """Make ``command`` and every command under it use paci's help style (in place)."""
    if hasattr(command, "rich_markup_mode"):
        command.rich_markup_mode = None
    for param in getattr(command, "params", []):
        if type(param) is TyperOption:
            param.__class__ = _WordedOption
        elif type(param) is TyperArgument:
            param.__class__ = _WordedArgument
    for sub in getattr(command, "commands", {}).values():
        polish(sub)


class PaciGroup(TyperGroup):
    """The root command group: applies :func:`polish` to the whole command tree."""

    def __init__(self, **attrs: Any) -> None:
        super().__init__(**attrs)
        polish(self)
