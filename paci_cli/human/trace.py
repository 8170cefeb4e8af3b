"""Human trace files (DESIGN §4, docs/trace-format.md): what the sensors saw of the operator.

Long CSV, one row per body part per time stamp; each part is a capsule in the robot base frame.
The loader streams the file, validates every row, and reports every problem as
``file:line:col: error[code]: message`` (the column is the CSV field's position).

Several people: a part named ``PERSON/PART`` (``p1/forearm``) belongs to that person; such a
part may first appear after the first time stamp (the person walks in), and a ``leave`` event
whose part column names the person (``p1``) or one of its parts takes it off the scene (it is no
longer sensed, which is not a sensor fault). In memory a departure is a row of radius 0.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import numpy as np

from paci_cli.errors import Diagnostic, UserError

COLUMNS = ("time", "part", "x1", "y1", "z1", "x2", "y2", "z2", "radius", "event")
EVENTS = ("confirm", "estop", "leave")
PERSON_SEPARATOR = "/"
"""Separates the person from the part in a part name (``p1/forearm``)."""
MAX_PROBLEMS = 50
"""Stop collecting problems after this many (a wrong file would list every line)."""
MAX_TRACE_BYTES = 64 << 20
"""Largest trace file paci reads [bytes]."""
MAX_TIME = 86_400.0
"""Latest time stamp a trace may have [s] (a day: longer is a unit mistake)."""
MAX_COORDINATE = 20.0
"""Largest |coordinate| of a body part in the robot base frame [m]."""
MAX_RADIUS = 2.0
"""Largest radius of a body part's capsule [m]."""


class TraceFileError(UserError):
    """A trace file has problems; ``diagnostics`` lists them."""


class TraceEvent(NamedTuple):
    """An operator event: ``confirm`` (ENTER after a wait) or ``estop``, at ``time`` [s]."""

    time: float
    kind: str


@dataclass
class PartTrack:
    """The rows of one body part: times [s] and capsules (ends [m], radius [m]).

    A row of radius 0 marks a departure: from then until its next row the part is not there.
    """

    name: str
    times: list[float] = field(default_factory=list)
    starts: list[tuple[float, float, float]] = field(default_factory=list)
    ends: list[tuple[float, float, float]] = field(default_factory=list)
    radii: list[float] = field(default_factory=list)

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(times, starts, ends, radii) as numpy arrays."""
        return (
            np.array(self.times),
            np.array(self.starts).reshape(-1, 3),
            np.array(self.ends).reshape(-1, 3),
            np.array(self.radii),
        )


@dataclass
class HumanTrace:
    """A validated trace: body parts in order of first appearance, and events by time."""

    parts: dict[str, PartTrack]
    events: list[TraceEvent]
    duration: float
    source: str = ""

    def confirms(self) -> list[float]:
        """Times of the ``confirm`` events [s], in order."""
        return [e.time for e in self.events if e.kind == "confirm"]

    def estops(self) -> list[float]:
        """Times of the ``estop`` events [s], in order."""
        return [e.time for e in self.events if e.kind == "estop"]

    def people(self) -> list[str]:
        """The people of the trace, in order of first appearance (``""``: unnamed parts)."""
        return list(dict.fromkeys(person_of(name) for name in self.parts))


def person_of(part: str) -> str:
    """The person a part name belongs to (``p1/forearm`` → ``p1``; ``forearm`` → ``""``)."""
    person, sep, _ = part.rpartition(PERSON_SEPARATOR)
    return person if sep else ""


def _leave(parts: dict[str, PartTrack], t: float, who: str) -> bool:
    """Mark the departure of a person or one part at ``t``; False when nothing matches."""
    tracks = [p for n, p in parts.items() if n == who or person_of(n) == who]
    for track in tracks:
        if track.radii[-1] > 0:
            track.times.append(t)
            track.starts.append(track.starts[-1])
            track.ends.append(track.ends[-1])
            track.radii.append(0.0)
    return bool(tracks)


def _col(name: str) -> int:
    return COLUMNS.index(name) + 1


def _checked_geometry(
    geometry: list[str], line: int, problem: Callable[..., None]
) -> tuple[list[float], bool]:
    """The seven numbers of a geometry row, field by field; (values, True) at the first bad one.

    The first field that is not a number, not finite or beyond its bound is reported through
    ``problem(line, col, code, message, hint)``.
    """
    values: list[float] = []
    for k, text in enumerate(geometry):
        col = k + 3
        try:
            value = float(text)
        except ValueError:
            problem(line, col, "trace-value", f"{COLUMNS[col - 1]}: {text!r} is not a number")
            return values, True
        if not math.isfinite(value):
            problem(line, col, "trace-value", f"{COLUMNS[col - 1]}: {text} is not finite")
            return values, True
        bound = MAX_RADIUS if k == 6 else MAX_COORDINATE
        if abs(value) > bound:
            problem(
                line,
                col,
                "trace-value",
                f"{COLUMNS[col - 1]}: {value:g} m is beyond {bound:g} m",
                "positions are metres in the robot base frame",
            )
            return values, True
        values.append(value)
    return values, False


def _rows(path: Path) -> Iterator[tuple[int, list[str]]]:
    with path.open(newline="", encoding="utf-8-sig") as handle:
        reader = csv.reader(handle)
        for row in reader:
            yield reader.line_num, row


def load_trace(path: Path, display: str | None = None) -> HumanTrace:
    """Read and validate a trace file.

    Checks: the header; the column count of every row; finite numbers; non-decreasing times;
    radius > 0; events known and without geometry; geometry rows with a part name; every part
    present at the first time stamp (no unknown part mid-file).

    Raises:
        TraceFileError: with every problem found (up to MAX_PROBLEMS).
    """
    name = display if display is not None else str(path)
    problems: list[Diagnostic] = []

    def problem(line: int, col: int, code: str, message: str, hint: str | None = None) -> None:
        problems.append(Diagnostic(name, line, col, code, message, hint))

    try:
        info = path.stat()
    except (OSError, ValueError):
        info = None
    if info is None or not path.is_file():
        message = f"no such file: {name}" if info is None else f"{name} is not a regular file"
        raise TraceFileError(
            f"no such trace {name}", [Diagnostic(name, 0, 0, "file-not-found", message)]
        )
    if info.st_size > MAX_TRACE_BYTES:
        message = f"the trace has {info.st_size} bytes; paci reads at most {MAX_TRACE_BYTES}"
        raise TraceFileError(message, [Diagnostic(name, 0, 0, "file-too-large", message)])
    parts: dict[str, PartTrack] = {}
    events: list[TraceEvent] = []
    last_time = -math.inf
    first_time: float | None = None
    header_seen = False
    try:
        for line, row in _rows(path):
            if len(problems) >= MAX_PROBLEMS:
                break
            if not row or (len(row) == 1 and not row[0].strip()):
                continue
            if not header_seen:
                header_seen = True
                got = [c.strip() for c in row]
                if tuple(got) != COLUMNS:
                    problem(
                        line,
                        1,
                        "trace-header",
                        "the header must be: " + ",".join(COLUMNS),
                        f"found: {','.join(got)[:120]}",
                    )
                    break
                continue
            if len(row) != len(COLUMNS):
                problem(line, 1, "trace-row", f"expected {len(COLUMNS)} fields, found {len(row)}")
                continue
            cells = list(map(str.strip, row))
            try:
                t = float(cells[0])
            except ValueError:
                problem(line, 1, "trace-value", f"time: {cells[0]!r} is not a number")
                continue
            if not math.isfinite(t):
                problem(line, 1, "trace-value", f"time: {cells[0]} is not a finite number")
                continue
            if not 0.0 <= t <= MAX_TIME:
                problem(
                    line,
                    1,
                    "trace-value",
                    f"time {t:g} s is outside [0, {MAX_TIME:g}] s",
                    "times are seconds from the start of the recording",
                )
                continue
            if t < last_time:
                problem(
                    line,
                    1,
                    "trace-order",
                    f"time {t:g} s goes back (the previous row is at {last_time:g} s)",
                    "rows must be sorted by time",
                )
                continue
            last_time = t
            event = cells[9]
            geometry = cells[2:9]
            if event:
                if event not in EVENTS:
                    from paci_cli.registry import did_you_mean

                    close = did_you_mean(event, list(EVENTS))
                    problem(
                        line,
                        _col("event"),
                        "trace-event",
                        f"unknown event {event!r}",
                        f"did you mean '{close}'?" if close else "events: " + ", ".join(EVENTS),
                    )
                    continue
                if event == "leave":
                    if any(geometry) or not cells[1]:
                        problem(
                            line,
                            _col("part"),
                            "trace-row",
                            "a leave row names a person or part and carries no geometry",
                        )
                    elif not _leave(parts, t, cells[1]):
                        problem(
                            line,
                            _col("part"),
                            "trace-part",
                            f"{cells[1]!r} leaves but no such person or part was seen before",
                        )
                    continue
                if any(geometry) or cells[1]:
                    problem(
                        line, _col("part"), "trace-row", "an event row carries no part or geometry"
                    )
                    continue
                events.append(TraceEvent(t, event))
                continue
            part = cells[1]
            if not part:
                problem(line, _col("part"), "trace-row", "a geometry row needs a part name")
                continue
            try:  # the common row: seven numbers within their bounds (NaN fails abs() <= ...)
                values = list(map(float, geometry))
                bad = not (
                    all(map(MAX_COORDINATE.__ge__, map(abs, values[:6])))
                    and abs(values[6]) <= MAX_RADIUS
                )
            except ValueError:
                bad = True
            if bad:  # find and report the first bad field, as the row is read field by field
                values, bad = _checked_geometry(geometry, line, problem)
            if bad:
                continue
            if values[6] <= 0:
                problem(line, _col("radius"), "trace-value", f"radius {values[6]:g} m must be > 0")
                continue
            if part not in parts:
                if first_time is None:
                    first_time = t
                elif t > first_time and not person_of(part):
                    problem(
                        line,
                        _col("part"),
                        "trace-part",
                        f"part {part!r} first appears at {t:g} s, after the first time stamp",
                        "list every body part at the first time stamp (a part keeps its last "
                        "pose, so a part may stand far away until it matters), or name it "
                        "PERSON/PART: a person may walk in later",
                    )
                    continue
            track = parts.get(part)
            if track is None:
                track = parts[part] = PartTrack(part)
            track.times.append(t)
            track.starts.append((values[0], values[1], values[2]))
            track.ends.append((values[3], values[4], values[5]))
            track.radii.append(values[6])
    except UnicodeDecodeError:
        problem(1, 1, "encoding", "the file is not UTF-8 text")
    except csv.Error as exc:
        problem(1, 1, "trace-row", f"not a CSV file: {exc}")
    if not header_seen and not problems:
        problem(
            1, 1, "trace-header", "the file is empty", "the first line is: " + ",".join(COLUMNS)
        )
    if problems:
        raise TraceFileError(f"{name}: {len(problems)} problem(s)", problems)
    duration = max(0.0, last_time)
    return HumanTrace(parts=parts, events=events, duration=duration, source=name)


def trace_from_rows(
    rows: list[tuple[float, str, tuple[float, ...], float, str]], source: str = "synthetic"
) -> HumanTrace:
    """The trace of rows (time, part, (x1, y1, z1, x2, y2, z2), radius, event), in memory.

    The rows are trusted (they come from :func:`paci_cli.human.synth.synthesize`); a file
    goes through :func:`load_trace`, which checks every row.
    """
    parts: dict[str, PartTrack] = {}
    events: list[TraceEvent] = []
    for t, part, coords, radius, event in rows:
        if event == "leave":
            _leave(parts, t, part)
            continue
        if event:
            events.append(TraceEvent(t, event))
            continue
        track = parts.setdefault(part, PartTrack(part))
        track.times.append(t)
        track.starts.append((coords[0], coords[1], coords[2]))
        track.ends.append((coords[3], coords[4], coords[5]))
        track.radii.append(radius)
    duration = max(0.0, rows[-1][0]) if rows else 0.0
    return HumanTrace(parts=parts, events=events, duration=duration, source=source)


def write_trace(path: Path, rows: list[tuple[float, str, tuple[float, ...], float, str]]) -> None:
    """Write rows (time, part, (x1, y1, z1, x2, y2, z2), radius, event) atomically."""
    import io

    from paci_cli.io import atomic_write_text

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    for t, part, coords, radius, event in rows:
        if event:
            writer.writerow([f"{t:.3f}", part, "", "", "", "", "", "", "", event])
        else:
            writer.writerow([f"{t:.3f}", part, *(f"{c:.4f}" for c in coords), f"{radius:.4f}", ""])
    atomic_write_text(path, buffer.getvalue())


def trace_rows(trace: HumanTrace) -> list[tuple[float, str, tuple[float, ...], float, str]]:
    """The rows of a trace, by time (parts in order of first appearance at equal times).

    A departure (radius 0) becomes a ``leave`` row; :func:`write_trace` writes the rows and
    :func:`load_trace` reads back the same trace.
    """
    order = {name: i for i, name in enumerate(trace.parts)}
    rows: list[tuple[float, int, str, tuple[float, ...], float, str]] = []
    for name, track in trace.parts.items():
        for t, s, e, r in zip(track.times, track.starts, track.ends, track.radii, strict=True):
            if r > 0:
                rows.append((t, order[name], name, (*s, *e), r, ""))
            else:
                rows.append((t, order[name], name, (), 0.0, "leave"))
    rows += [(e.time, -1, "", (), 0.0, e.kind) for e in trace.events]
    rows.sort(key=lambda row: (row[0], row[1]))
    return [(t, name, coords, r, event) for t, _, name, coords, r, event in rows]
