"""ISO/TS 15066 protective separation distance S_p for a sweep's grid points.

    S_p = S_h + S_r + S_s + C + Z_d + Z_r

S_h = v_h (T_r + T_s): the human's approach while the robot reacts and stops;
S_r = v_r T_r: the robot's travel during its reaction time;
S_s = v_r T_s / 2: its stopping distance (constant deceleration);
C: intrusion distance (body parts reaching past the sensed shape);
Z_d: sensor position uncertainty; Z_r: robot position uncertainty.
T_r = sensor period + sensor latency + one control cycle; v_r is the largest tool speed of the
executed segments and T_s the longest joint stopping time at the joint acceleration limits.
A sweep reports, per grid point, the margin t - S_p with S_p's terms and inputs, so that a
reader sees how far each reaction distance is from the protective distance, and why.
See docs/separation.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from paci_cli.human.sensor import SensorOptions

if TYPE_CHECKING:
    from paci_cli.kin.robot import RobotModel
    from paci_cli.plan.model import Plan


@dataclass(frozen=True, slots=True)
class SeparationParameters:
    """Inputs of S_p [m, m/s, s]; every one can be overridden."""

    human_speed: float = 1.6
    intrusion: float = 0.0
    robot_uncertainty: float = 0.005
    sensor_uncertainty: float | None = None
    """None: sqrt(3) × the sensor noise (the noise is per coordinate)."""


@dataclass(frozen=True, slots=True)
class SeparationDistance:
    """S_p, its terms [m] and their inputs: T_r, T_s [s], v_r, v_h [m/s]."""

    human: float
    robot_reaction: float
    robot_stopping: float
    intrusion: float
    sensor: float
    robot_position: float
    reaction_time: float
    stopping_time: float
    robot_speed: float
    human_speed: float

    @property
    def total(self) -> float:
        """S_p [m]."""
        return (
            self.human
            + self.robot_reaction
            + self.robot_stopping
            + self.intrusion
            + self.sensor
            + self.robot_position
        )


def protective_distance(
    params: SeparationParameters,
    robot_speed: float,
    stopping_time: float,
    sensor: SensorOptions,
    control_rate: float,
) -> SeparationDistance:
    """S_p for the given robot motion [m/s, s], sensing and control rate [Hz] (module doc)."""
    reaction = 1.0 / sensor.rate + sensor.latency + 1.0 / control_rate
    uncertainty = (
        params.sensor_uncertainty
        if params.sensor_uncertainty is not None
        else math.sqrt(3.0) * sensor.noise
    )
    return SeparationDistance(
        human=params.human_speed * (reaction + stopping_time),
        robot_reaction=robot_speed * reaction,
        robot_stopping=0.5 * robot_speed * stopping_time,
        intrusion=params.intrusion,
        sensor=uncertainty,
        robot_position=params.robot_uncertainty,
        reaction_time=reaction,
        stopping_time=stopping_time,
        robot_speed=robot_speed,
        human_speed=params.human_speed,
    )


def robot_motion(plan: Plan, robot: RobotModel) -> tuple[float, float]:
    """Largest tool speed [m/s] over the plan and the longest joint stopping time there [s]."""
    best_speed, stop_time = 0.0, 0.0
    accel = np.array(plan.robot.limits.acceleration)
    for segment in plan.segments:
        q = np.array(segment.trajectory.q)
        qd = np.array(segment.trajectory.qd)
        if len(q) < 2:
            continue
        stride = max(1, len(q) // 100)
        positions = np.array([robot.tool_pose(x).translation for x in q[::stride]])
        dt = segment.trajectory.step * stride
        speed = float(np.max(np.linalg.norm(np.diff(positions, axis=0), axis=1) / dt))
        best_speed = max(best_speed, speed)
        stop_time = max(stop_time, float(np.max(np.abs(qd) / accel)))
    return best_speed, stop_time


def margin_columns(t: float, sp: SeparationDistance) -> dict[str, float]:
    """A summary row's S_p columns: t - S_p, S_p, its terms and inputs [m, m/s, s]."""
    return {
        "t_minus_s_p": round(t - sp.total, 4),
        "s_p": round(sp.total, 4),
        "sp_human": round(sp.human, 4),
        "sp_robot_reaction": round(sp.robot_reaction, 4),
        "sp_robot_stopping": round(sp.robot_stopping, 4),
        "sp_intrusion": round(sp.intrusion, 4),
        "sp_sensor": round(sp.sensor, 4),
        "sp_robot_position": round(sp.robot_position, 4),
        "sp_human_speed": round(sp.human_speed, 4),
        "sp_robot_speed": round(sp.robot_speed, 4),
        "sp_reaction_time": round(sp.reaction_time, 4),
        "sp_stopping_time": round(sp.stopping_time, 4),
    }
