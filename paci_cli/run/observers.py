"""Observers of a run (py_trees' visitors): the tick loop tells them; they never steer it.

The recorder writes the run directory, a live view draws the progress; a new one (a ROS
publisher, a metrics exporter) is a class with these four methods, given to the loop.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Protocol

from paci_cli.human.sensor import SensorReading
from paci_cli.results.summary import RunSummary
from paci_cli.run.follower import Command
from paci_cli.run.recorder import RunRecorder

if TYPE_CHECKING:
    from paci_cli.run.segment import SegmentRun


class RunObserver(Protocol):
    """What the loop tells an observer, in order, as the run goes."""

    def event(self, record: dict[str, Any]) -> None:
        """An event happened (``{time, segment, type, ...}``)."""

    def sample(self, t: float, reading: SensorReading) -> None:
        """A new sensor sample arrived at ``t`` [s]."""

    def cycle(self, t: float, segment: SegmentRun, distance: float, command: Command) -> None:
        """A control cycle at ``t`` [s] ended with ``command``; separation ``distance`` [m]."""

    def finish(self, summary: RunSummary) -> None:
        """The run ended."""


class RecorderObserver:
    """Feeds a :class:`RunRecorder` (telemetry.csv, events.jsonl, sensed.csv, summary.json)."""

    def __init__(self, recorder: RunRecorder) -> None:
        self.recorder = recorder
        self._row = recorder.cycle

    def event(self, record: dict[str, Any]) -> None:
        """Append the event."""
        self.recorder.event(record)

    def sample(self, t: float, reading: SensorReading) -> None:
        """Record the sample as the robot saw it."""
        self.recorder.sample(t, reading.names, reading.capsules)

    def cycle(self, t: float, segment: SegmentRun, distance: float, command: Command) -> None:
        """Append a telemetry row."""
        follower = segment.follower
        self._row(
            t,
            segment.segment.id,
            segment.active_name,
            segment.costs,
            distance,
            follower.progress(),
            follower.sigma,
            command.q,
        )

    def finish(self, summary: RunSummary) -> None:
        """Move the run directory into place, summary last."""
        self.recorder.finish(summary.model_dump(mode="json", by_alias=True))


class LiveView:
    """Adapts an ``on_cycle(time, segment, distance)`` callback to an observer."""

    def __init__(self, on_cycle: Callable[[float, SegmentRun, float], None]) -> None:
        self.on_cycle = on_cycle

    def event(self, record: dict[str, Any]) -> None:
        """Events are not shown live."""

    def sample(self, t: float, reading: SensorReading) -> None:
        """Samples are not shown live."""

    def cycle(self, t: float, segment: SegmentRun, distance: float, command: Command) -> None:
        """Show the cycle."""
        self.on_cycle(t, segment, distance)

    def finish(self, summary: RunSummary) -> None:
        """Nothing to close."""
