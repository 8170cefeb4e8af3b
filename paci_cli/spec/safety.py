"""Safety distances that can hold: t − emergency against the robot's stopping distance.

When the operator stands still in a segment's way, the robot sees them only at the next
sensor sample, reacts at the next control cycle, and then decelerates along its path within
the joint acceleration limits. Between crossing the reaction distance t and standing still it
travels about

    stop = v (T_r + T_s / 2),   T_r = 1 / sensor rate + 1 / control rate

(v: the tool's largest speed in the segment at the scaled velocity limits; T_s: the longest
joint stopping time at the scaled acceleration limits). If ``t − emergency < stop``, the
fail-safe ends the run where a stop was meant (issue 16). The speed is estimated along the
joint-space line between the segment's resolved configurations (what the compiler plans when
the way is free), with the path rate at the scaled limits, so validate needs no plan.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from paci_cli.errors import Diagnostic
from paci_cli.spec.load import LoadedTask

if TYPE_CHECKING:
    from paci_cli.kin.robot import FloatArray, RobotModel
    from paci_cli.spec.configurations import SegmentConfigurations

SENSOR_RATE = 5.0
"""Sensor rate the check assumes [Hz] (``paci run --sensor-rate`` default)."""
CONTROL_RATE = 100.0
"""Control rate the check assumes [Hz] (``paci run --rate`` default)."""
SAMPLES = 21
"""Points per joint-space line at which the tool speed is evaluated."""


@dataclass(frozen=True, slots=True)
class StoppingDistance:
    """How far the robot travels from sensing the operator to standing still.

    Attributes:
        distance: the stopping distance [m].
        speed: the tool's largest speed [m/s].
        reaction_time: T_r [s]; stopping_time: T_s [s].
    """

    distance: float
    speed: float
    reaction_time: float
    stopping_time: float


def stopping_distance(
    robot: RobotModel,
    path: list[FloatArray],
    velocity_scale: float,
    acceleration_scale: float,
    sensor_rate: float = SENSOR_RATE,
    control_rate: float = CONTROL_RATE,
) -> StoppingDistance:
    """The stopping distance of a motion along the joint-space polyline ``path`` [rad].

    Each line is followed at the fastest path rate the scaled joint velocity limits allow;
    the tool speed is ``|J_v(q) dq/dt|`` at :data:`SAMPLES` points per line.
    """
    import pinocchio as pin

    v_lim = robot.velocity_limits * velocity_scale
    a_lim = robot.acceleration_limits * acceleration_scale
    speed, stop_time = 0.0, 0.0
    data = robot.model.createData()
    for a, b in itertools.pairwise(path):
        delta = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
        if not np.any(np.abs(delta) > 1e-9):
            continue
        rate = float(np.min(v_lim[np.abs(delta) > 1e-9] / np.abs(delta[np.abs(delta) > 1e-9])))
        qd = delta * rate
        stop_time = max(stop_time, float(np.max(np.abs(qd) / a_lim)))
        for s in np.linspace(0.0, 1.0, SAMPLES):
            q = np.asarray(a, dtype=float) + s * delta
            jac = pin.computeFrameJacobian(
                robot.model, data, q, robot.tool_frame_id, pin.LOCAL_WORLD_ALIGNED
            )
            speed = max(speed, float(np.linalg.norm(jac[:3] @ qd)))
    reaction = 1.0 / sensor_rate + 1.0 / control_rate
    return StoppingDistance(speed * (reaction + stop_time / 2), speed, reaction, stop_time)


def check_stopping_distances(
    loaded: LoadedTask, robot: RobotModel, segments: list[SegmentConfigurations | None]
) -> list[Diagnostic]:
    """Warn for each moving segment whose ``t − emergency`` is below its stopping distance."""
    from paci_cli.techniques._motion import MotionSpec

    task = loaded.task
    defaults = task.defaults
    out: list[Diagnostic] = []
    for i, (segment, configs) in enumerate(zip(task.segments, segments, strict=False)):
        if configs is None or not configs.targets or type(segment.behavior).for_waits:
            continue
        v_scale, a_scale = task.robot.velocity_scale, task.robot.acceleration_scale
        if isinstance(segment.plan, MotionSpec):
            v_scale *= segment.plan.velocity_scale
            a_scale *= segment.plan.acceleration_scale
        stop = stopping_distance(robot, [configs.start, *configs.targets], v_scale, a_scale)
        d = segment.behavior.distances(defaults.distances)
        margin = d.reaction - d.emergency
        if margin >= stop.distance or margin <= 0:  # margin <= 0 is a distance-order error
            continue
        overrides = segment.behavior.reaction_distance is not None
        where: tuple[str | int, ...] = (
            ("segments", i, "behavior", "reaction_distance") if overrides else ("segments", i, "id")
        )
        out.append(
            Diagnostic(
                *_position(loaded, where),
                "stopping-distance",
                f"segment '{segment.id}': t - emergency distance = {margin:.3f} m is less than "
                f"the robot's stopping distance {stop.distance:.3f} m (tool up to "
                f"{stop.speed:.2f} m/s, reaction {stop.reaction_time:.2f} s at a {SENSOR_RATE:g} "
                f"Hz sensor, stop {stop.stopping_time:.2f} s): a still operator in its way "
                "triggers the fail-safe",
                f"raise its reaction_distance to at least "
                f"{math.ceil((d.emergency + stop.distance) * 100) / 100:.2f} m, "
                "or lower its velocity_scale",
                severity="warning",
            )
        )
    return out


def _position(loaded: LoadedTask, loc: tuple[str | int, ...]) -> tuple[str, int, int]:
    mark = loaded.mark(*loc)
    return mark.file, mark.line, mark.col
