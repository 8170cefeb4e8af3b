"""A clean trace file read in bulk gives the trace the row-by-row reader gives; others fall back.

``load_trace`` reads a clean file (plain ASCII, no quotes or spaces, exact header, ten fields a
row) in bulk (``human/trace_fast.py``). Whatever the file — valid, or broken in any of the ways
the row-by-row checks report — the result must be that of the row-by-row reader: the same
trace, or the same diagnostics.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paci_cli.human import trace_fast
from paci_cli.human.trace import COLUMNS, TraceFileError, load_trace

EXAMPLES = Path(__file__).parent.parent / "examples" / "traces"


def _number(draw: Any, bound: float) -> str:
    return f"{draw(st.floats(-bound, bound, allow_nan=False)):.{draw(st.integers(0, 6))}f}"


@st.composite
def _trace_text(draw: Any) -> str:
    parts = draw(
        st.lists(
            st.sampled_from(["torso", "forearm", "p1/hand", "p2/head"]), min_size=1, max_size=3
        )
    )
    parts = list(dict.fromkeys(parts))
    lines = [",".join(COLUMNS)]
    t = 0.0
    for _ in range(draw(st.integers(1, 12))):
        kind = draw(st.sampled_from(["rows", "rows", "rows", "confirm", "estop", "leave"]))
        if kind == "rows":
            for part in parts:
                coords = [_number(draw, 1.5) for _ in range(6)]
                radius = f"{draw(st.floats(0.01, 0.3)):.4f}"
                lines.append(",".join([f"{t:.3f}", part, *coords, radius, ""]))
        elif kind == "leave":
            lines.append(f"{t:.3f},{draw(st.sampled_from(parts))},,,,,,,,leave")
        else:
            lines.append(f"{t:.3f},,,,,,,,,{kind}")
        t += draw(st.sampled_from([0.0, 0.1, 0.25]))
    return "\n".join(lines) + "\n"


BREAKS = [
    None,
    ("replace", ",0.", ", 0."),  # a space
    ("replace", ",", '","'),  # quotes
    ("replace", "\n", "\r\n"),  # Windows line ends
    ("replace", "forearm", "forearm\t"),
    ("replace", ",confirm", ",confrim"),  # an unknown event
    ("replace", ",estop", "x,estop"),  # an event with geometry
    ("line", "nan"),  # a number that is not finite
    ("line", "abc"),  # not a number
    ("line", "99.0"),  # beyond the bounds
    ("line", "-0.5"),  # a negative radius, or a time going back
    ("drop", None),  # a field missing
    ("swap", None),  # rows out of order
    ("blank", None),  # an empty line
    ("late", None),  # a part first appearing later
    ("header", None),
]


def _broken(text: str, how: Any, index: int, column: int) -> str:
    if how is None:
        return text
    lines = text.split("\n")[:-1]
    body = 1 + index % max(1, len(lines) - 1)
    if how[0] == "replace":
        return text.replace(how[1], how[2], 1)
    if how[0] == "line" and body < len(lines):
        cells = lines[body].split(",")
        cells[column % len(cells)] = how[1]
        lines[body] = ",".join(cells)
    elif how[0] == "drop" and body < len(lines):
        lines[body] = lines[body].rsplit(",", 1)[0]
    elif how[0] == "swap" and body + 1 < len(lines):
        lines[body], lines[body + 1] = lines[body + 1], lines[body]
    elif how[0] == "blank":
        lines.insert(body, "")
    elif how[0] == "late" and body < len(lines):
        cells = lines[-1].split(",")
        if cells[1] and not cells[9]:
            cells[1] = "elbow"
            lines.append(",".join(cells))
    elif how[0] == "header":
        lines[0] = lines[0].replace("radius", "r")
    return "\n".join(lines) + "\n"


def _read(path: Path) -> Any:
    try:
        return load_trace(path)
    except TraceFileError as exc:
        return [str(d) for d in exc.diagnostics]


def _row_by_row(path: Path, monkeypatch: pytest.MonkeyPatch) -> Any:
    with monkeypatch.context() as patch:
        patch.setattr(trace_fast, "clean_trace", lambda text, source: None)
        return _read(path)


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    text=_trace_text(),
    how=st.sampled_from(BREAKS),
    index=st.integers(0, 40),
    column=st.integers(0, 9),
)
def test_bulk_and_row_by_row_reading_agree(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, text: str, how: Any, index: int, column: int
) -> None:
    path = tmp_path / "t.csv"
    path.write_bytes(_broken(text, how, index, column).encode())
    assert _read(path) == _row_by_row(path, monkeypatch)
    if how is None and ",leave" not in text:  # a clean file does take the bulk way
        assert trace_fast.clean_trace(text, str(path)) is not None


@pytest.mark.parametrize("case", ["case1", "case2", "case3"])
def test_the_example_traces_are_read_in_bulk(case: str, monkeypatch: pytest.MonkeyPatch) -> None:
    path = EXAMPLES / f"{case}.csv"
    text = path.read_bytes().decode("utf-8-sig")
    bulk = trace_fast.clean_trace(text, str(path))
    assert bulk is not None
    assert bulk == _row_by_row(path, monkeypatch)
    assert bulk.parts and bulk.confirms()
