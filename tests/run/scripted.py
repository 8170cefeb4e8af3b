"""Scripted test doubles for the online loop: a sensor with no person, a segment driver."""

from __future__ import annotations

import numpy as np

from paci_cli.backends.sim import SimBackend
from paci_cli.human.sensor import SensorReading
from paci_cli.kin.collision import CapsuleSet
from paci_cli.run.loop import OnlineRun, RunOptions

EMPTY = CapsuleSet(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0))


class NobodySensor:
    """A sensor that never sees anyone (the distances are scripted by the test)."""

    noise = 0.0

    def read(self, t: float) -> SensorReading:
        return SensorReading(int(t * 5), t, (), EMPTY, None)


def segment_driver(plan, robot, segment_id, options=None):
    """An OnlineRun positioned at the start of ``segment_id``, and that SegmentRun."""
    run = OnlineRun(plan, robot, NobodySensor(), [], [], SimBackend(), options or RunOptions(), [])
    index = [s.id for s in plan.segments].index(segment_id)
    return run, run.start_segment(index, 0.0, None)


def drive(segment, distances, dt=0.01, t0=0.0):
    """Step ``segment`` through the given distance per cycle; the active controller per cycle."""
    active = []
    for k, d in enumerate(distances):
        segment.step(t0 + k * dt, dt, d)
        active.append(segment.active_name)
    return active
