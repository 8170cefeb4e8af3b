"""The run directory: events.jsonl, telemetry.csv, sensed.csv and summary.json (DESIGN §5).

Files grow in a hidden partial folder as the run goes (flushed every ``flush_every`` cycles)
and move into the run directory only when the run ends, summary last, so an interrupted or
killed run never replaces a finished one, and Ctrl-C still leaves a complete, valid run.
"""

from __future__ import annotations

import json
import math
import os
import shutil
from pathlib import Path
from typing import Any, TextIO

from paci_cli.io import atomic_write_text


def cost_columns() -> tuple[str, ...]:
    """Controllers with a cost column in telemetry.csv: every registered one that has a cost.

    A controller module that registers itself appears here with no other change.
    """
    from paci_cli.controllers import CONTROLLERS

    return tuple(e.kind for e in CONTROLLERS if e.value.costed)


def _json_value(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


class RunRecorder:
    """Writes the run directory incrementally and atomically."""

    def __init__(self, out: Path, joint_names: list[str], flush_every: int = 500) -> None:
        self.out = out
        out.mkdir(parents=True, exist_ok=True)
        self.partial = out / f".partial-{os.getpid()}"
        if self.partial.exists():
            shutil.rmtree(self.partial)
        self.partial.mkdir()
        self.events: TextIO = (self.partial / "events.jsonl").open("w", encoding="utf-8")
        self.telemetry: TextIO = (self.partial / "telemetry.csv").open("w", encoding="utf-8")
        self.cost_columns = cost_columns()
        columns = [
            "time",
            "segment",
            "controller",
            *(f"cost_{c}" for c in self.cost_columns),
            "separation",
            "progress",
            "rate",
            *(f"q{i + 1}" for i in range(len(joint_names))),
        ]
        self.telemetry.write(",".join(columns) + "\n")
        self.sensed: TextIO = (self.partial / "sensed.csv").open("w", encoding="utf-8")
        self.sensed.write("time,part,x1,y1,z1,x2,y2,z2,radius\n")
        self.flush_every = flush_every
        self.cycles = 0
        self._rows: list[str] = []
        self._formats: dict[tuple[tuple[str, ...], bool, int], str] = {}

    def event(self, record: dict[str, Any]) -> None:
        """Append one event (a JSON object per line)."""
        clean = {k: _json_value(v) for k, v in record.items()}
        self.events.write(json.dumps(clean, separators=(",", ":")) + "\n")

    def _format(self, present: tuple[str, ...], separation_known: bool, joints: int) -> str:
        key = (present, separation_known, joints)
        fmt = self._formats.get(key)
        if fmt is None:
            costs = ",".join("%.6g" if c in present else "" for c in self.cost_columns)
            sep = "%.5f" if separation_known else ""
            # joints to 1e-9 rad, so that the finite differences of the commanded positions
            # (the accelerations a drive sees) are not swamped by rounding
            fmt = f"%.3f,%s,%s,{costs},{sep},%.4f,%.4f," + ",".join(["%.9f"] * joints) + "\n"
            self._formats[key] = fmt
        return fmt

    def cycle(
        self,
        t: float,
        segment: str,
        controller: str,
        costs: dict[str, float],
        separation: float,
        progress: float,
        rate: float,
        q: Any,
    ) -> None:
        """Append one telemetry row (formatted with a cached format string)."""
        present = tuple(c for c in self.cost_columns if c in costs)
        known = not math.isinf(separation)
        fmt = self._format(present, known, len(q))
        values: list[Any] = [t, segment, controller, *(costs[c] for c in present)]
        if known:
            values.append(separation)
        values += [progress, rate, *q.tolist()]
        self._rows.append(fmt % tuple(values))
        self.cycles += 1
        if self.cycles % self.flush_every == 0:
            self.flush()

    def sample(self, t: float, names: tuple[str, ...], capsules: Any) -> None:
        """Record a new sensor sample as the robot saw it (noise included)."""
        for k, name in enumerate(names):
            a, b = capsules.starts[k], capsules.ends[k]
            self.sensed.write(
                f"{t:.3f},{name},{a[0]:.4f},{a[1]:.4f},{a[2]:.4f},"
                f"{b[0]:.4f},{b[1]:.4f},{b[2]:.4f},{capsules.radii[k]:.4f}\n"
            )

    def flush(self) -> None:
        """Write the buffered rows and events to the partial files."""
        self.telemetry.write("".join(self._rows))
        self._rows.clear()
        self.telemetry.flush()
        self.events.flush()
        self.sensed.flush()

    def finish(self, summary: dict[str, Any]) -> None:
        """Close the files, move them into the run directory, write the summary last."""
        self.flush()
        self.events.close()
        self.telemetry.close()
        self.sensed.close()
        for name in ("events.jsonl", "telemetry.csv", "sensed.csv"):
            os.replace(self.partial / name, self.out / name)
        self.partial.rmdir()
        atomic_write_text(self.out / "summary.json", json.dumps(summary, indent=2) + "\n")
