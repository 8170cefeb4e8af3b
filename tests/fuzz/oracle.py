"""The crash oracle: run the CLI in-process on fuzzed inputs and judge what it did.

A fuzzed input may be accepted (exit 0), refused (exit 1 with located diagnostics) or, for a
run, end in fail-safe (exit 4). Everything else is a finding: exit 3 (internal error), any other
code, an uncaught exception, a traceback in the output, a refusal that names no input file, or
a hang. Hangs are caught by a work bound, not a clock: a profile hook counts Python calls and
aborts the command past :data:`MAX_CALLS`, so a run that would loop for ever fails the same way
on any machine.
"""

from __future__ import annotations

import os
import re
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import FrameType
from typing import Any

from typer.testing import CliRunner

from paci_cli.cli.app import app

EXAMPLES = int(os.environ.get("PACI_FUZZ_EXAMPLES", "0")) or None
"""Examples per fuzz target (``PACI_FUZZ_EXAMPLES`` scales the whole suite up)."""

MAX_CALLS = 30_000_000
"""Python function calls one command may make before it counts as a hang."""

_LOCATED = re.compile(r"^(?P<file>.+?)(:\d+:\d+)?: (error|warning)\[[a-z0-9-]+\]: ")


def examples(default: int) -> int:
    """Examples for one target: ``PACI_FUZZ_EXAMPLES`` when set, else ``default``."""
    return EXAMPLES if EXAMPLES is not None else default


class WorkBoundExceeded(BaseException):
    """A command made more than :data:`MAX_CALLS` Python calls: treated as a hang."""


@dataclass
class Outcome:
    """What one command did."""

    args: list[str]
    exit_code: int
    output: str
    exception: BaseException | None


def _guard() -> Any:
    calls = [0]

    def profile(frame: FrameType, event: str, arg: Any) -> None:
        if event == "call":
            calls[0] += 1
            if calls[0] > MAX_CALLS:
                sys.setprofile(None)
                raise WorkBoundExceeded(f"more than {MAX_CALLS} calls")

    return profile


def invoke(args: Sequence[str]) -> Outcome:
    """Run ``paci ARGS`` in-process under the work bound."""
    runner = CliRunner()
    sys.setprofile(_guard())
    try:
        result = runner.invoke(app, list(args), catch_exceptions=True)
    finally:
        sys.setprofile(None)
    exception = result.exception
    if isinstance(exception, SystemExit):
        exception = None
    return Outcome(list(args), result.exit_code, result.output, exception)


def problems(outcome: Outcome, inputs: Iterable[str], allowed: Iterable[int] = (0, 1)) -> list[str]:
    """Everything wrong with an outcome (empty: the command behaved).

    Args:
        outcome: the command's result.
        inputs: display names of the files it was given; a refusal must name one of them (or
            a file they name, such as a parent task or a URDF, given as a prefix).
        allowed: exit codes that are not findings.
    """
    found: list[str] = []
    if isinstance(outcome.exception, WorkBoundExceeded):
        return [f"hang: {outcome.exception}"]
    if outcome.exception is not None:
        found.append(f"uncaught {type(outcome.exception).__name__}: {outcome.exception}")
    if outcome.exit_code not in set(allowed):
        found.append(f"exit {outcome.exit_code}")
    if "Traceback (most recent call last)" in outcome.output or "internal error" in outcome.output:
        found.append("traceback or internal error in the output")
    if outcome.exit_code == 1:
        names = [str(n) for n in inputs]
        lines = [line for line in outcome.output.splitlines() if line and not line[0].isspace()]
        diagnostics = [m for m in (_LOCATED.match(line) for line in lines) if m]
        errors = [line for line in lines if line.startswith("error: ")]
        if not diagnostics and not errors:
            found.append("refused without a diagnostic")
        for m in diagnostics:
            file = m.group("file")
            if not (file in names or file.startswith("--") or Path(file).exists()):
                found.append(f"diagnostic names an unknown file: {file}")
        for line in errors:
            if not any(n in line for n in names):
                found.append(f"unlocated: {line}")
    return found


def report(findings: list[tuple[str, Outcome, list[str]]], keep: Path) -> str:
    """A readable summary of the first findings (their inputs are kept under ``keep``)."""
    lines = [f"{len(findings)} finding(s); inputs kept in {keep}"]
    for label, outcome, found in findings[:8]:
        lines.append(f"- {label}: paci {' '.join(outcome.args)}")
        lines += [f"    {f}" for f in found]
        lines += [f"    | {line}" for line in outcome.output.splitlines()[:6]]
    return "\n".join(lines)
