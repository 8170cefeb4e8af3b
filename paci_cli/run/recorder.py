"""The run directory: events.jsonl, telemetry.csv, sensed.csv and summary.json (DESIGN §5).

Files grow in a hidden staging folder beside the run directory as the run goes (flushed every
``flush_every`` cycles). When the run ends the summary is written there too, and the whole
folder takes the place of the run directory with one rename (the previous run is renamed aside
first and removed only after). So at every moment the run directory holds either the previous
run or the new one, whole: a SIGKILL or Ctrl-C at any point never mixes two runs, and a run
that fails (a full disk) leaves the previous one untouched and no litter (:meth:`discard`).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
import shutil
import tempfile
from pathlib import Path
from typing import Any, TextIO

from paci_cli.io import (
    STAGING,
    OutputError,
    atomic_replace_dir,
    atomic_write_text,
    output_error,
)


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


RUN_FILES = frozenset({"summary.json", "events.jsonl", "telemetry.csv", "sensed.csv"})
"""What a run directory holds; a folder with anything else is never replaced."""
OPTIONAL_FILES = frozenset({"received.csv", "sensing.json"})
"""What a run directory may also hold: a live human source's record (run/received.py)."""


def _check_target(out: Path) -> None:
    """Refuse a run directory name that is a file, or a folder that is not a run's."""
    if out.is_symlink() or (out.exists() and not out.is_dir()):
        raise OutputError(f"cannot write the run directory {out}: a file has that name")
    if out.is_dir():
        try:
            names = {p.name for p in out.iterdir()}
        except OSError as exc:
            raise output_error(out, exc) from None
        others = sorted(names - RUN_FILES - OPTIONAL_FILES)
        if others:
            raise OutputError(
                f"cannot write the run directory {out}: it holds other files ({others[0]}, ...) "
                "and a run replaces its folder whole; give a new or a run's folder"
            )


def _remove_orphans(out: Path) -> None:
    """Remove staging folders of this run directory whose process no longer exists."""
    pattern = re.compile(rf"^\.{re.escape(out.name)}\.partial-(\d+)-")
    for candidate in out.parent.iterdir() if out.parent.is_dir() else ():
        match = pattern.match(candidate.name)
        if match is None or not candidate.is_dir():
            continue
        try:
            os.kill(int(match.group(1)), 0)
        except ProcessLookupError:
            shutil.rmtree(candidate, ignore_errors=True)
        except (PermissionError, OverflowError, ValueError):
            continue


class RunRecorder:
    """Writes the run directory incrementally and atomically."""

    def __init__(self, out: Path, joint_names: list[str], flush_every: int = 500) -> None:
        self.out = out
        if "\x00" in str(out):
            raise OutputError(f"cannot write {out!r}: the name contains a NUL byte")
        _check_target(out)
        try:
            out.parent.mkdir(parents=True, exist_ok=True)
            _remove_orphans(out)
            prefix = f".{out.name}.partial-{os.getpid()}-"
            self.partial = Path(tempfile.mkdtemp(prefix=prefix, dir=out.parent))
            STAGING.add(self.partial)
            self.events: TextIO = (self.partial / "events.jsonl").open("w", encoding="utf-8")
            self.telemetry: TextIO = (self.partial / "telemetry.csv").open("w", encoding="utf-8")
            self.sensed: TextIO = (self.partial / "sensed.csv").open("w", encoding="utf-8")
        except OSError as exc:
            self.discard()
            raise output_error(out, exc) from None
        self.finished = False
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
        """Write the buffered rows and events to the partial files.

        Raises:
            OutputError: the disk is full or the folder went away (a sentence, exit 1).
        """
        try:
            self.telemetry.write("".join(self._rows))
            self._rows.clear()
            self.telemetry.flush()
            self.events.flush()
            self.sensed.flush()
        except OSError as exc:
            raise output_error(self.out, exc) from None

    def finish(self, summary: dict[str, Any]) -> None:
        """Close the files, write the summary, put the whole folder in place with one rename.

        Raises:
            OutputError: a write or the rename failed; the previous run directory is unchanged.
        """
        try:
            self.flush()
            for handle in (self.events, self.telemetry, self.sensed):
                handle.close()
            atomic_write_text(self.partial / "summary.json", json.dumps(summary, indent=2) + "\n")
            atomic_replace_dir(self.partial, self.out)
            self.finished = True
            STAGING.discard(self.partial)
        except OSError as exc:
            raise output_error(self.out, exc) from None
        finally:
            if not self.finished:
                self.discard()

    def discard(self) -> None:
        """Drop an unfinished run: close and remove the staging folder (the run dir is kept)."""
        for name in ("events", "telemetry", "sensed"):
            handle = getattr(self, name, None)
            if handle is not None:
                with contextlib.suppress(OSError):
                    handle.close()
        partial = getattr(self, "partial", None)
        if partial is not None and not getattr(self, "finished", False):
            shutil.rmtree(partial, ignore_errors=True)
        STAGING.discard(partial)
