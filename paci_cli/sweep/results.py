"""results.csv (one row per execution, appended as they finish) and summary.csv.

results.csv is appended and flushed row by row while a sweep runs (completion order), and
rewritten in (point, repeat) order when it ends, so that the same sweep gives the same bytes on
any executor. On ``--resume`` every complete row is checked against the sweep (columns, point,
repeat, seed, parameter values, status, numbers); a damaged file is refused with the line and
column of each problem.
"""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any, NamedTuple

from paci_cli.errors import Diagnostic, UserError
from paci_cli.io import atomic_write_text
from paci_cli.sweep.execution import STATUSES
from paci_cli.sweep.stats import METHOD, interval_seed, time_stats

MAX_PROBLEMS = 20
"""Most problems of a damaged results.csv reported at once."""


class Expected(NamedTuple):
    """What the row of one (point, repeat) must hold: its seed and the point's values."""

    seed: int
    values: dict[str, float]


def _cell(value: Any) -> str:
    text = str(value)
    return " ".join(text.split()) if "\n" in text or "\r" in text else text


class ResultsFile:
    """Appends execution rows durably; on resume, knows (and checks) which are done.

    A row is written and flushed to disk as soon as its execution finishes, so an interrupted
    sweep (Ctrl-C, or even a killed process) keeps every finished row; a partial last line
    left by a kill is dropped when the file is opened again.

    Args:
        path: the results file.
        columns: its header.
        expected: for every (point, repeat) of the sweep, its seed and values.
        resume: keep (and check) the rows already in the file.

    Raises:
        UserError: ``resume`` and a row that does not belong to this sweep or is damaged.
    """

    def __init__(
        self,
        path: Path,
        columns: list[str],
        expected: Mapping[tuple[int, int], Expected],
        resume: bool,
    ) -> None:
        self.path = path
        self.columns = columns
        self.expected = expected
        self.rows: dict[tuple[int, int], list[str]] = {}
        if resume and path.exists():
            self._load()
        else:
            atomic_write_text(path, ",".join(columns) + "\n")
        self.handle = path.open("a", encoding="utf-8", newline="")
        self.writer = csv.writer(self.handle, lineterminator="\n")

    @property
    def done(self) -> set[tuple[int, int]]:
        """The (point, repeat) pairs with a row."""
        return set(self.rows)

    def _load(self) -> None:
        name = str(self.path)
        try:
            text = self.path.read_text(encoding="utf-8")
        except UnicodeDecodeError as exc:
            raise _damaged(name, 0, 0, f"not UTF-8 text ({exc.reason})") from None
        complete = text if text.endswith("\n") else text[: text.rfind("\n") + 1]
        problems: list[Diagnostic] = []
        reader = csv.reader(io.StringIO(complete))
        try:
            header = next(reader, [])
            if header != self.columns:
                raise _damaged(
                    name,
                    1,
                    1,
                    f"the header is {','.join(header)!r}; this sweep writes "
                    f"{','.join(self.columns)!r}",
                )
            line = reader.line_num
            for cells in reader:
                problem = self._check(cells)
                if problem is not None:
                    col, message = problem
                    problems.append(_diagnostic(name, line + 1, col, message))
                    if len(problems) >= MAX_PROBLEMS:
                        break
                else:
                    self.rows[(int(cells[0]), int(cells[1]))] = cells
                line = reader.line_num
        except csv.Error as exc:
            problems.append(_diagnostic(name, reader.line_num, 1, f"not CSV: {exc}"))
        if problems:
            raise UserError(f"{name} is damaged", problems)
        if complete != text:
            atomic_write_text(self.path, complete)

    def _check(self, cells: list[str]) -> tuple[int, str] | None:
        """(column, problem) of a row of this sweep, or None when it is sound."""
        if len(cells) != len(self.columns):
            return 1, f"{len(cells)} fields; the header has {len(self.columns)}"
        col = {name: 1 + sum(len(c) + 1 for c in cells[:k]) for k, name in enumerate(self.columns)}
        try:
            key = (int(cells[0]), int(cells[1]))
        except ValueError:
            return 1, "point and repeat must be whole numbers"
        expected = self.expected.get(key)
        if expected is None:
            return 1, f"point {key[0]}, repeat {key[1]} is not part of this sweep"
        if key in self.rows:
            return 1, f"point {key[0]}, repeat {key[1]} appears twice"
        if cells[2] != str(expected.seed):
            return col["seed"], f"seed {cells[2]!r}; this sweep gives it {expected.seed}"
        for name, value in expected.values.items():
            try:
                ok = math.isclose(float(cells[self.columns.index(name)]), round(value, 6))
            except ValueError:
                ok = False
            if not ok:
                shown = cells[self.columns.index(name)]
                return col[name], (
                    f"{name} = {shown!r}; point {key[0]} of this sweep has {name} = {value:g}"
                )
        status = cells[self.columns.index("status")]
        if status not in STATUSES:
            return col["status"], f"unknown status {status!r} (one of {', '.join(STATUSES)})"
        for name in self.columns[self.columns.index("execution_time") :]:
            try:
                float(cells[self.columns.index(name)])
            except ValueError:
                return col[name], f"{name} = {cells[self.columns.index(name)]!r} is not a number"
        return None

    def append(self, row: dict[str, Any]) -> None:
        """Write one row and make it durable.

        The row is kept before it is written, so that Ctrl-C arriving during the write (or
        the fsync) still leaves it in the file that :meth:`close` rewrites.
        """
        cells = [_cell(row.get(k, "")) for k in self.columns]
        self.rows[(int(row["point"]), int(row["repeat"]))] = cells
        self.writer.writerow(cells)
        self.handle.flush()
        os.fsync(self.handle.fileno())

    def close(self) -> None:
        """Close the file and rewrite it in (point, repeat) order (atomically)."""
        self.handle.close()
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(self.columns)
        writer.writerows(self.rows[key] for key in sorted(self.rows))
        atomic_write_text(self.path, buffer.getvalue())

    def records(self) -> list[dict[str, str]]:
        """Every row as {column: text}, in (point, repeat) order."""
        return [dict(zip(self.columns, self.rows[k], strict=True)) for k in sorted(self.rows)]


def _diagnostic(name: str, line: int, col: int, message: str) -> Diagnostic:
    return Diagnostic(
        name,
        line,
        col,
        "sweep-results",
        message,
        "drop --resume (or use another --out) to start this sweep afresh",
    )


def _damaged(name: str, line: int, col: int, message: str) -> UserError:
    return UserError(f"{name} is damaged", [_diagnostic(name, line, col, message)])


def read_rows(path: Path) -> list[dict[str, str]]:
    """Every complete row of a results.csv, sorted by (point, repeat)."""
    text = path.read_text(encoding="utf-8")
    complete = text if text.endswith("\n") else text[: text.rfind("\n") + 1]
    rows = list(csv.DictReader(io.StringIO(complete)))
    return sorted(rows, key=lambda r: (int(r["point"]), int(r["repeat"])))


def _mean(values: list[float]) -> float:
    finite = [v for v in values if not math.isnan(v)]
    return round(sum(finite) / len(finite), 4) if finite else math.nan


def summarize(
    rows: Iterable[Mapping[str, str]],
    parameters: list[str],
    seed: int,
    extra: Mapping[int, Mapping[str, Any]],
) -> list[dict[str, Any]]:
    """Per grid point: counts by status, statistics of the completed executions, mechanism.

    Args:
        rows: results rows.
        parameters: the swept parameters.
        seed: the sweep's seed (seeds each point's bootstrap).
        extra: per point, columns to add (t and the S_p margin).
    """
    groups: dict[int, list[Mapping[str, str]]] = {}
    for row in rows:
        groups.setdefault(int(row["point"]), []).append(row)
    out = []
    for point in sorted(groups):
        items = groups[point]
        done = [r for r in items if r["status"] == "completed"]
        failsafe = sum(1 for r in items if r["status"] == "failsafe")
        stats = time_stats([float(r["execution_time"]) for r in done], interval_seed(seed, point))

        def mean_of(column: str, rows: list[Mapping[str, str]] = done) -> float:
            return _mean([float(r[column]) for r in rows])

        out.append(
            {
                "point": point,
                **{p: float(items[0][p]) for p in parameters},
                **{k: v for k, v in extra.get(point, {}).items() if k == "t"},
                "executions": len(items),
                "completed": len(done),
                "failsafe": failsafe,
                "other": len(items) - len(done) - failsafe,
                "stats_over": "completed",
                "mean_time": round(stats.mean, 4),
                "median_time": round(stats.median, 4),
                "std_time": round(stats.std, 4),
                "ci95_low": round(stats.low, 4),
                "ci95_high": round(stats.high, 4),
                "ci_method": METHOD,
                "few": stats.few,
                "stopped": sum(1 for r in done if int(float(r["stops"])) > 0),
                "mean_first_stop_separation": mean_of("first_stop_separation"),
                "mean_stopped_time": mean_of("stopped_time"),
                "mean_attempts": mean_of("attempts"),
                "mean_planning_time": mean_of("planning_time"),
                "mean_detour_time": mean_of("detour_time"),
                "mean_detour_length": mean_of("detour_length"),
                **{k: v for k, v in extra.get(point, {}).items() if k != "t"},
            }
        )
    return out


def write_summary(path: Path, summary: list[dict[str, Any]]) -> None:
    """Write summary.csv atomically."""
    if not summary:
        atomic_write_text(path, "")
        return
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(summary[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(summary)
    atomic_write_text(path, buffer.getvalue())
