"""Checks of single answers: each returns why an answer is refused, or ``None``.

An answer reaches the task only through one of these, so no answer can make the wizard raise
anything but a located :class:`~paci_cli.errors.UserError`.
"""

from __future__ import annotations

import math
import re

from paci_cli.authoring.questions import Check

MAX_MAGNITUDE = 1e6
"""Largest number an answer may hold (an absolute bound against overflow further on)."""

_IDENTIFIER = re.compile(r"^[A-Za-z0-9_.\-]{1,64}$")


def parse_numbers(answer: str) -> list[float] | None:
    """The numbers of an answer separated by spaces or commas; None if one is not a number."""
    values: list[float] = []
    for part in answer.replace(",", " ").split():
        try:
            value = float(part)
        except ValueError:
            return None
        if not math.isfinite(value) or abs(value) > MAX_MAGNITUDE:
            return None
        values.append(value)
    return values


def numbers(count: int | None, what: str = "numbers") -> Check:
    """``count`` finite numbers (any count >= 1 when None)."""
    wanted = f"{count} {what}" if count is not None else f"one or more {what}"

    def check(answer: str) -> str | None:
        values = parse_numbers(answer)
        if values is None or not values or (count is not None and len(values) != count):
            return f"give {wanted} separated by spaces"
        return None

    return check


def vector(answer: str) -> list[float]:
    """The numbers of an answer that :func:`numbers` accepted."""
    values = parse_numbers(answer)
    if values is None:  # pragma: no cover - guarded by the check
        raise ValueError(answer)
    return values


def integer(low: int, high: int) -> Check:
    """An integer in [low, high]."""

    def check(answer: str) -> str | None:
        text = answer.strip()
        if not re.fullmatch(r"[+-]?\d{1,9}", text) or not low <= int(text) <= high:
            return f"a whole number from {low} to {high}"
        return None

    return check


def number(low: float, high: float, low_open: bool = True) -> Check:
    """A number in (low, high] (or [low, high] when not ``low_open``)."""

    def check(answer: str) -> str | None:
        values = parse_numbers(answer)
        left = "(" if low_open else "["
        if values is None or len(values) != 1:
            return f"a number in {left}{low:g}, {high:g}]"
        value = values[0]
        if (value <= low if low_open else value < low) or value > high:
            return f"a number in {left}{low:g}, {high:g}]"
        return None

    return check


def identifier(taken: list[str] | None = None, allow_empty: bool = True) -> Check:
    """A name of letters, digits and ``_.-`` (at most 64), not one of ``taken``."""

    def check(answer: str) -> str | None:
        if not answer:
            return None if allow_empty else "a name (letters, digits, _ . -)"
        if not _IDENTIFIER.fullmatch(answer):
            return f"{answer!r} is not a name: use letters, digits, _ . - (at most 64)"
        if taken and answer in taken:
            return f"{answer!r} is taken"
        return None

    return check


def nonempty(what: str) -> Check:
    """Any text but an empty one, on one line."""

    def check(answer: str) -> str | None:
        if not answer.strip():
            return what
        if "\n" in answer or "\r" in answer:
            return "one line of text"
        return None

    return check


def one_line(answer: str) -> str | None:
    """Any text on one line (possibly empty)."""
    return "one line of text" if "\n" in answer or "\r" in answer else None


def costs(controllers: tuple[str, ...], terms: tuple[str, ...]) -> Check:
    """Cost overrides ``controller.term=number`` of a behaviour's controllers."""
    from paci_cli.registry import did_you_mean

    def check(answer: str) -> str | None:
        for item in answer.replace(",", " ").split():
            key, equals, value = item.partition("=")
            controller, dot, term = key.partition(".")
            if not equals or not dot:
                return f"{item!r}: write controller.term=number, e.g. {controllers[0]}.base=4"
            if controller not in controllers:
                close = did_you_mean(controller, list(controllers))
                also = f" (did you mean '{close}'?)" if close else ""
                return (
                    f"{item!r}: no controller {controller!r}{also}; one of {', '.join(controllers)}"
                )
            if term not in terms:
                return f"{item!r}: no cost term {term!r}; one of {', '.join(terms)}"
            values = parse_numbers(value)
            if values is None or len(values) != 1:
                return f"{item!r}: {value!r} is not a number"
            if term != "base" and values[0] < 0:
                return f"{item!r}: {term} must be >= 0"
        return None

    return check


def parse_costs(answer: str) -> dict[str, dict[str, float]]:
    """The table of an answer that :func:`costs` accepted."""
    table: dict[str, dict[str, float]] = {}
    for item in answer.replace(",", " ").split():
        key, _, value = item.partition("=")
        controller, _, term = key.partition(".")
        table.setdefault(controller, {})[term] = vector(value)[0]
    return table
