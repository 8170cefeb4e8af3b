"""The run directory: events.jsonl, telemetry.csv, sensed.csv and summary.json (DESIGN §5).

Files grow in a hidden staging folder beside the run directory as the run goes: a telemetry
row is formatted in its cycle (a few microseconds: less work than buffering its numbers and
formatting them later, and no cycle formats hundreds of rows), sensor samples and events are
buffered and formatted at the flush, and everything is written in bulk every ``flush_every``
cycles. When the run ends the summary is written there too, and the whole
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

import numpy as np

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


_SENSED = "," + ",".join(["%.4f"] * 7) + "\n"
"""A sensed.csv row after its time and part name: both ends [m] and the radius [m]."""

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
        self._text: list[str] = []
        """Telemetry rows formatted since the last flush."""
        self._samples: list[tuple[float, tuple[str, ...], Any]] = []
        self._events: list[dict[str, Any]] = []
        self._heads: dict[tuple[tuple[str, ...], bool], tuple[str, tuple[str, ...]]] = {}
        self._tail = ",".join(["%.9f"] * len(joint_names)) + "\n"
        self._last_q: list[float] | None = None
        """The joints of the last row, whose text is ``_last_q_text``."""
        self._last_q_text = ""

    def event(self, record: dict[str, Any]) -> None:
        """Append one event (a JSON object per line; its fields are numbers and strings)."""
        self._events.append({k: _json_value(v) for k, v in record.items()})  # text at flush

    def _head(self, costs: tuple[str, ...], separation_known: bool) -> tuple[str, tuple[str, ...]]:
        """The format of a row's columns before the joints, and the cost columns it fills."""
        key = (costs, separation_known)
        head = self._heads.get(key)
        if head is None:
            present = tuple(c for c in self.cost_columns if c in costs)
            text = ",".join("%.6g" if c in present else "" for c in self.cost_columns)
            sep = "%.5f" if separation_known else ""
            head = f"%.3f,%s,%s,{text},{sep},%.4f,%.4f,", present
            self._heads[key] = head
        return head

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
        """Format one telemetry row (joints to 1e-9 rad); the text is written when flushed.

        A row formatted as it comes costs less than its numbers buffered and formatted at the
        flush (no copies of the costs and joints, one pass), and no cycle formats many rows.

        Args:
            t: time [s].
            segment: the segment's id.
            controller: the active controller.
            costs: each controller's cost.
            separation: robot-human distance [m] (inf: nobody sensed).
            progress: fraction of the path done [0, 1].
            rate: path rate σ [-].
            q: the commanded joints [rad].
        """
        known = not math.isinf(separation)
        key = (tuple(costs), known)
        head = self._heads.get(key)
        if head is None:
            head = self._head(*key)
        text, present = head
        if known:
            row = text % (
                t,
                segment,
                controller,
                *map(costs.__getitem__, present),
                separation,
                progress,
                rate,
            )
        else:
            row = text % (
                t,
                segment,
                controller,
                *map(costs.__getitem__, present),
                progress,
                rate,
            )
        # joints to 1e-9 rad, so that the finite differences of the commanded positions (the
        # accelerations a drive sees) are not swamped by rounding; a robot at rest repeats its
        # row, formatted once
        joints = q.tolist()
        if joints != self._last_q:
            self._last_q = joints
            self._last_q_text = self._tail % tuple(joints)
        self._text.append(row + self._last_q_text)
        self.cycles += 1
        if self.cycles % self.flush_every == 0:
            self.flush()

    def sample(self, t: float, names: tuple[str, ...], capsules: Any) -> None:
        """Record a new sensor sample as the robot saw it (noise included).

        The capsules are kept as they are (a reading's arrays are never changed after it is
        made) and turned into numbers when the rows are formatted.
        """
        if names:
            self._samples.append((t, names, capsules))

    def _format_samples(self) -> str:
        """The buffered samples as sensed.csv text."""
        out = []
        for t, names, capsules in self._samples:
            stamp = f"{t:.3f},"
            for name, start, end, radius in zip(  # the doubles np.hstack would join
                names,
                np.asarray(capsules.starts, dtype=float).tolist(),
                np.asarray(capsules.ends, dtype=float).tolist(),
                np.asarray(capsules.radii, dtype=float).tolist(),
                strict=True,
            ):
                out.append(stamp + name + _SENSED % (*start, *end, radius))
        self._samples.clear()
        return "".join(out)

    def flush(self) -> None:
        """Write the buffered rows and events to the partial files.

        Raises:
            OutputError: the disk is full or the folder went away (a sentence, exit 1).
        """
        try:
            self.events.write(
                "".join(json.dumps(e, separators=(",", ":")) + "\n" for e in self._events)
            )
            self._events.clear()
            self.telemetry.write("".join(self._text))
            self._text.clear()
            self.sensed.write(self._format_samples())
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
