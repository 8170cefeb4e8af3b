"""Reading a run directory back: the one reader compare, report, send-edo and sweeps use.

Every file is checked when read — summary.json against :class:`RunSummary`, each line of
events.jsonl against :class:`Event`, telemetry.csv for its columns, numbers and continuity —
and every problem is reported as ``file:line:col: error[run-dir]: …``.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

from pydantic import ValidationError

from paci_cli.errors import Diagnostic, UserError
from paci_cli.run.summary import Event, RunSummary

MAX_RUN_FILE_BYTES = 512 << 20
"""Largest run file paci reads [bytes] (a run of hours at 100 Hz is far below)."""

REQUIRED_COLUMNS = ("time", "segment", "controller", "separation", "progress", "rate")


@dataclass(frozen=True)
class RunDirectory:
    """A run as written by ``paci run``.

    Attributes:
        path: the folder. summary: summary.json. events: events.jsonl, in order.
        telemetry: telemetry.csv by column (strings as written; empty: no value).
        joints: the names of the joint columns (``q1`` …) in order.
    """

    path: Path
    summary: RunSummary
    events: list[Event]
    telemetry: dict[str, list[str]]
    joints: list[str]

    @property
    def name(self) -> str:
        """The folder's name."""
        return self.path.name


def _error(file: Path, line: int, message: str, hint: str | None = None) -> UserError:
    return UserError(
        message, [Diagnostic(str(file), line, 1 if line else 0, "run-dir", message, hint)]
    )


def _text(path: Path) -> str:
    try:
        size = path.stat().st_size
        if size > MAX_RUN_FILE_BYTES:
            raise _error(
                path, 0, f"{path.name} has {size} bytes; paci reads at most {MAX_RUN_FILE_BYTES}"
            )
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise _error(
            path,
            0,
            f"not a run directory: {path.name} is missing",
            "give a folder written by paci run",
        ) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise _error(path, 0, f"cannot read {path.name}: {exc}") from None


def read_summary(folder: Path) -> RunSummary:
    """summary.json of a run directory, validated."""
    path = folder / "summary.json"
    try:
        return RunSummary.model_validate_json(_text(path))
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"])
        raise _error(
            path,
            0,
            f"summary.json is not a paci run summary: {where}: {first['msg']}",
            "written by another version of paci? run it again",
        ) from None


def _events(folder: Path) -> list[Event]:
    path = folder / "events.jsonl"
    out = []
    for number, line in enumerate(_text(path).splitlines(), start=1):
        if not line.strip():
            continue
        try:
            out.append(Event.model_validate_json(line))
        except ValidationError as exc:
            raise _error(path, number, f"not an event: {exc.errors()[0]['msg']}") from None
    return out


def _telemetry(folder: Path, summary: RunSummary) -> tuple[dict[str, list[str]], list[str]]:
    path = folder / "telemetry.csv"
    rows = list(csv.reader(_text(path).splitlines()))
    if not rows:
        raise _error(path, 1, "telemetry.csv is empty (no header)")
    header = rows[0]
    missing = [c for c in REQUIRED_COLUMNS if c not in header]
    if missing:
        raise _error(path, 1, f"telemetry.csv lacks the column(s) {', '.join(missing)}")
    joints = [c for c in header if c.startswith("q") and c[1:].isdigit()]
    if not joints:
        raise _error(path, 1, "telemetry.csv has no joint columns (q1, q2, …)")
    known = {s.id for s in summary.segments}
    columns: dict[str, list[str]] = {c: [] for c in header}
    numeric = [c for c in header if c not in ("segment", "controller")]
    last_time = -math.inf
    step = 1.0 / summary.rate
    for number, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise _error(path, number, f"{len(row)} values for {len(header)} columns")
        record = dict(zip(header, row, strict=True))
        for c in numeric:
            value = record[c]
            if value == "" and c not in joints and c != "time":
                continue
            try:
                x = float(value)
            except ValueError:
                raise _error(path, number, f"{c} = {value!r} is not a number") from None
            if not math.isfinite(x):
                raise _error(path, number, f"{c} = {value!r} is not finite")
        t = float(record["time"])
        if t < last_time or (last_time > -math.inf and abs(t - last_time - step) > 1e-3 + 1e-9):
            raise _error(path, number, f"time {t:g} s does not follow {last_time:g} s by one cycle")
        last_time = t
        if record["segment"] not in known:
            raise _error(
                path,
                number,
                f"segment {record['segment']!r} is not in summary.json",
                "files of different runs?",
            )
        for c in header:
            columns[c].append(record[c])
    return columns, joints


def read_run_directory(folder: Path) -> RunDirectory:
    """Read and check a run directory (summary, events, telemetry).

    Raises:
        UserError: a file is missing, unreadable or inconsistent (located).
    """
    if not folder.is_dir():
        raise UserError(
            f"not a run directory: {folder}",
            [Diagnostic(str(folder), 0, 0, "run-dir", f"no such folder: {folder}")],
        )
    summary = read_summary(folder)
    events = _events(folder)
    telemetry, joints = _telemetry(folder, summary)
    return RunDirectory(folder, summary, events, telemetry, joints)
