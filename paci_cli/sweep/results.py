"""results.csv (one row per execution, appended as they finish) and summary.csv."""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from paci_cli.io import atomic_write_text


class ResultsFile:
    """Appends execution rows durably; on resume, knows which (point, repeat) are done.

    A row is written and flushed to disk as soon as its execution finishes, so an interrupted
    sweep (Ctrl-C, or even a killed process) keeps every finished row; a partial last line
    left by a kill is dropped when the file is opened again.
    """

    def __init__(self, path: Path, columns: list[str], resume: bool) -> None:
        self.path = path
        self.columns = columns
        self.done: dict[tuple[int, int], dict[str, str]] = {}
        if resume and path.exists():
            self._load()
        else:
            atomic_write_text(path, ",".join(columns) + "\n")
        self.handle = path.open("a", encoding="utf-8", newline="")
        self.writer = csv.DictWriter(self.handle, fieldnames=columns, lineterminator="\n")

    def _load(self) -> None:
        text = self.path.read_text(encoding="utf-8")
        complete = text if text.endswith("\n") else text[: text.rfind("\n") + 1]
        rows = list(csv.DictReader(io.StringIO(complete)))
        header = complete.splitlines()[0].split(",") if complete else []
        if header != self.columns:
            raise ValueError(
                f"{self.path} has columns {header}, this sweep writes {self.columns}: "
                "use another --out or drop --resume"
            )
        for row in rows:
            self.done[(int(row["point"]), int(row["repeat"]))] = row
        if complete != text:
            atomic_write_text(self.path, complete)

    def append(self, row: dict[str, Any]) -> None:
        """Write one row and make it durable."""
        self.writer.writerow({k: row.get(k, "") for k in self.columns})
        self.handle.flush()
        os.fsync(self.handle.fileno())
        self.done[(int(row["point"]), int(row["repeat"]))] = {k: str(v) for k, v in row.items()}

    def close(self) -> None:
        """Close the file."""
        self.handle.close()


def read_rows(path: Path) -> list[dict[str, str]]:
    """Every complete row of a results.csv, sorted by (point, repeat)."""
    text = path.read_text(encoding="utf-8")
    complete = text if text.endswith("\n") else text[: text.rfind("\n") + 1]
    rows = list(csv.DictReader(io.StringIO(complete)))
    return sorted(rows, key=lambda r: (int(r["point"]), int(r["repeat"])))


def t_quantile(n: int) -> float:
    """Two-sided 95 % Student-t quantile for n samples (n - 1 degrees of freedom)."""
    if n < 2:
        return math.nan
    from scipy.stats import t as student

    return float(student.ppf(0.975, n - 1))


def summarize(
    rows: Iterable[dict[str, str]], parameters: list[str], extra: dict[int, dict[str, Any]]
) -> list[dict[str, Any]]:
    """Per grid point: parameters, n, mean, std and 95 % interval of the execution time."""
    groups: dict[int, list[dict[str, str]]] = {}
    for row in rows:
        groups.setdefault(int(row["point"]), []).append(row)
    out = []
    for point in sorted(groups):
        items = groups[point]
        times = [float(r["execution_time"]) for r in items if r["status"] == "completed"]
        n = len(times)
        mean = sum(times) / n if n else math.nan
        std = math.sqrt(sum((x - mean) ** 2 for x in times) / (n - 1)) if n > 1 else math.nan
        half = t_quantile(n) * std / math.sqrt(n) if n > 1 else math.nan
        out.append(
            {
                "point": point,
                **{p: float(items[0][p]) for p in parameters},
                "executions": len(items),
                "completed": n,
                "mean_time": round(mean, 4),
                "std_time": round(std, 4),
                "ci95_low": round(mean - half, 4),
                "ci95_high": round(mean + half, 4),
                **extra.get(point, {}),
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
