"""What a run reads of the human: the ``--human`` source made a sensor, with its operator events.

A recorded source (CSV, bag) is sampled by the emulated sensor (``--sensor-rate``, noise,
latency, ``--stale-after``); a live source is its own sensor. After a live run the run
directory gets what was received: ``received.csv`` (a trace of the received frames, in the
tracker's time, replayable with ``paci run --human received.csv``) and ``sensing.json`` (message
count, message ages: diagnostics, not results).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from paci_cli.human.sensor import EmulatedSensor, Sensor, SensorOptions
from paci_cli.human.trace import HumanTrace


@dataclass
class HumanInput:
    """The run's human side: a sensor, the operator's e-stops and confirmations [s]."""

    sensor: Sensor
    estops: list[float]
    confirms: list[float]
    kind: str = "none"
    live: bool = False

    def record(self, folder: Path) -> None:
        """Write what a live source received into the run directory ``folder``."""
        rows = getattr(self.sensor, "rows", None)
        if not self.live or rows is None or not folder.is_dir():
            return
        import json

        from paci_cli.human.trace import write_trace
        from paci_cli.io import atomic_write_text

        write_trace(folder / "received.csv", list(rows))
        diagnostics: dict[str, Any] = self.sensor.diagnostics()  # type: ignore[attr-defined]
        atomic_write_text(
            folder / "sensing.json", json.dumps(diagnostics, indent=2, sort_keys=True) + "\n"
        )

    def close(self) -> None:
        """Disconnect a live source."""
        close = getattr(self.sensor, "close", None)
        if callable(close):
            close()


def human_input(
    human: str | Path | None, map_path: Path | None, options: SensorOptions
) -> HumanInput:
    """Open ``--human`` (with ``--map``) as the run's sensor.

    Raises:
        UserError: a bad source, map or recording (nothing is run).
    """
    if human is None:
        empty = HumanTrace(parts={}, events=[], duration=0.0, source="")
        return HumanInput(EmulatedSensor(empty, options), [], [])
    from paci_cli.human.sources import open_source

    opened = open_source(str(human), map_path, options.stale_after)
    if opened.sensor is not None:
        return HumanInput(opened.sensor, [], [], opened.kind, live=True)
    trace = opened.trace
    if trace is None:
        raise RuntimeError(f"source {opened.kind} gave neither a trace nor a sensor")
    return HumanInput(EmulatedSensor(trace, options), trace.estops(), trace.confirms(), opened.kind)
