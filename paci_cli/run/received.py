"""The run directory of a run against a live source: also what the source received.

:class:`LiveRunRecorder` writes the human source's record (``received.csv``, ``sensing.json``;
docs/sensing.md) into the staging folder just before the run directory is put in place, so
the whole folder, received data included, appears in one rename like every run's.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from paci_cli.run.recorder import RunRecorder


class LiveRunRecorder(RunRecorder):
    """A :class:`RunRecorder` that lets ``record(folder)`` add files before the final rename.

    Args:
        out: the run directory.
        joint_names: the robot's joints (telemetry columns).
        record: writes the source's files into the folder it is given.
    """

    def __init__(self, out: Path, joint_names: list[str], record: Callable[[Path], None]) -> None:
        super().__init__(out, joint_names)
        self.record = record

    def finish(self, summary: dict[str, Any]) -> None:
        """Write the received data into the staging folder, then finish as every run."""
        try:
            self.record(self.partial)
        except OSError as exc:
            from paci_cli.io import output_error

            self.discard()
            raise output_error(self.out, exc) from None
        super().finish(summary)
