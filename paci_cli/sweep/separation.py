"""ISO/TS 15066 protective separation distance S_p for a sweep's grid points.

    S_p = S_h + S_r + S_s + C + Z_d + Z_r

S_h = v_h (T_r + T_s): the human's approach while the robot reacts and stops;
S_r = v_r T_r: the robot's travel during its reaction time;
S_s = v_r T_s / 2: its stopping distance (constant deceleration);
C: intrusion distance (body parts reaching past the sensed shape);
Z_d: sensor position uncertainty; Z_r: robot position uncertainty.
T_r = sensor period + sensor latency + one control cycle; v_r is the largest tool speed of the
executed segments and T_s the longest joint stopping time at the joint acceleration limits.
See docs/separation.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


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
    """S_p and its terms [m]."""

    human: float
    robot_reaction: float
    robot_stopping: float
    intrusion: float
    sensor: float
    robot_position: float
    reaction_time: float
    stopping_time: float
    robot_speed: float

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
    sensor_rate: float,
    sensor_latency: float,
    sensor_noise: float,
    control_rate: float,
) -> SeparationDistance:
    """S_p for the given robot motion and sensing (see the module doc)."""
    reaction = 1.0 / sensor_rate + sensor_latency + 1.0 / control_rate
    sensor = (
        params.sensor_uncertainty
        if params.sensor_uncertainty is not None
        else math.sqrt(3.0) * sensor_noise
    )
    return SeparationDistance(
        human=params.human_speed * (reaction + stopping_time),
        robot_reaction=robot_speed * reaction,
        robot_stopping=0.5 * robot_speed * stopping_time,
        intrusion=params.intrusion,
        sensor=sensor,
        robot_position=params.robot_uncertainty,
        reaction_time=reaction,
        stopping_time=stopping_time,
        robot_speed=robot_speed,
    )
