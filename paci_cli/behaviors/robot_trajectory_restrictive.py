"""Robot trajectory (restrictive): the trajectory is never modified; emergencies fail safe."""

from __future__ import annotations

from typing import ClassVar, Literal

from paci_cli.behaviors.base import BehaviorSpec, Cost


class RobotTrajectoryRestrictiveBehavior(
    BehaviorSpec, title="behavior: robot_trajectory_restrictive"
):
    """Alert only, the trajectory is never modified; an emergency ends the run in fail-safe."""

    kind: Literal["robot_trajectory_restrictive"]
    controllers: ClassVar[tuple[str, ...]] = ("alert",)
    default_costs: ClassVar[dict[str, Cost]] = {
        "alert": Cost(base=0.0, dist=0.05, delay=0.0),
    }


Spec = RobotTrajectoryRestrictiveBehavior
"""The name the registry looks the model up by."""
