"""The operator alarm: it follows the separation, not segment boundaries or stops.

The alarm is the alert controller's means (paper §5): it is armed in every segment whose
behaviour has the ``alert`` controller, whichever controller is active (it keeps sounding
while stop and go holds the robot), and it sounds while the separation is within the
segment's alert distance. Passing from one armed segment to the next does not toggle it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from paci_cli.backends.base import RobotBackend

if TYPE_CHECKING:
    from paci_cli.run.segment import SegmentRun

HYSTERESIS = 0.01
"""The alarm goes off only once the separation exceeds the alert distance by this [m]."""


class Alarm:
    """Switches the backend's alarm and reports each change as an ``alert`` event."""

    def __init__(self, backend: RobotBackend) -> None:
        self.backend = backend
        self.sounding = False

    def update(self, t: float, segment: SegmentRun, distance: float) -> None:
        """Follow this cycle's separation [m] in ``segment``."""
        armed = "alert" in segment.behavior.controllers and not segment.failsafe
        limit = segment.distances.alert + (HYSTERESIS if self.sounding else 0.0)
        on = armed and distance <= limit
        if on != self.sounding:
            self.set(on, t, segment, distance)

    def steady(self, segment: SegmentRun, distance: float) -> bool:
        """True when :meth:`update` with this separation [m] in ``segment`` changes nothing."""
        armed = "alert" in segment.behavior.controllers and not segment.failsafe
        limit = segment.distances.alert + (HYSTERESIS if self.sounding else 0.0)
        return (armed and distance <= limit) == self.sounding

    def set(self, on: bool, t: float, segment: SegmentRun, distance: float) -> None:
        """Switch the alarm and record it in ``segment``."""
        self.sounding = on
        if on:
            segment.stats.alerts += 1
        self.backend.alert(on, f"segment {segment.segment.id}: keep clear")
        shown = None if math.isinf(distance) else round(distance, 4)
        segment.emit("alert", t, on=on, distance=shown)
