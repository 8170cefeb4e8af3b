"""Reading a clean trace file in bulk: the same trace as the row-by-row checks, at half the cost.

:func:`paci_cli.human.trace.load_trace` reads a file row by row and reports every problem at
its line and column. Most files have none: plain ASCII with no quotes, spaces or carriage
returns, the exact header, ten fields a row, numbers that convert. For such a file
:func:`clean_trace` splits the text and converts whole columns with the same ``float()``, and
makes every check of the row-by-row reader on the columns; at the first doubt (anything it does
not handle, any check that fails) it returns ``None`` and the row-by-row reader runs instead and
says what is wrong. So a file gives the same trace, or the same diagnostics, either way.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from paci_cli.human.trace import HumanTrace


def clean_trace(text: str, source: str) -> HumanTrace | None:
    """The trace of a clean file's ``text`` (BOM removed), or ``None`` to read it row by row."""
    from paci_cli.human.trace import (
        COLUMNS,
        MAX_COORDINATE,
        MAX_RADIUS,
        MAX_TIME,
        HumanTrace,
        PartTrack,
        TraceEvent,
        person_of,
    )

    if not text.isascii() or " " in text or '"' in text:
        return None
    lines = text.split("\n")
    if not all(map(str.isprintable, lines)):  # no carriage return, tab, NUL...
        return None
    if lines[-1] == "":
        lines.pop()
    if len(lines) < 2 or lines[0] != ",".join(COLUMNS):
        return None
    rows = [line.split(",") for line in lines[1:]]
    if set(map(len, rows)) != {len(COLUMNS)}:
        return None
    columns = list(zip(*rows, strict=True))
    try:
        times = list(map(float, columns[0]))
    except ValueError:
        return None
    # within [0, MAX_TIME] (NaN fails both) and non-decreasing
    if not (
        all(map(MAX_TIME.__ge__, times))
        and all(map((0.0).__le__, times))
        and all(map(float.__le__, times[:-1], times[1:]))
    ):
        return None
    last = times[-1]  # the last row's, event or not
    kinds = columns[9]
    events: list[TraceEvent] = []
    if any(kinds):  # event rows: known (a leave is read row by row), no part, no geometry
        for i, kind in enumerate(kinds):
            if kind:
                if kind not in ("confirm", "estop") or any(rows[i][1:9]):
                    return None
                events.append(TraceEvent(times[i], kind))
        times = [t for t, kind in zip(times, kinds, strict=True) if not kind]
        rows = [row for row in rows if not row[9]]
        columns = list(zip(*rows, strict=True)) if rows else [()] * len(COLUMNS)
    parts = columns[1]
    if not all(parts):  # a geometry row needs a part name
        return None
    try:
        x1, y1, z1, x2, y2, z2, radii = (list(map(float, c)) for c in columns[2:9])
    except ValueError:
        return None
    coordinates = (x1, y1, z1, x2, y2, z2)
    if not (
        all(all(map(MAX_COORDINATE.__ge__, map(abs, c))) for c in coordinates)
        and all(map(MAX_RADIUS.__ge__, radii))
        and all(map((0.0).__lt__, radii))
    ):
        return None
    first: dict[str, int] = {}
    for i, part in enumerate(parts):
        if part not in first:
            first[part] = i
    if first:  # every part (but a person's) is there at the first time stamp
        start = times[0]
        if any(times[i] > start and not person_of(p) for p, i in first.items()):
            return None
    tracks = {part: PartTrack(part) for part in first}
    for part, t, s, e, r in zip(
        parts, times, zip(x1, y1, z1, strict=True), zip(x2, y2, z2, strict=True), radii, strict=True
    ):
        track = tracks[part]
        track.times.append(t)
        track.starts.append(s)
        track.ends.append(e)
        track.radii.append(r)
    return HumanTrace(parts=tracks, events=events, duration=max(0.0, last), source=source)
