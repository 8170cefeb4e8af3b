"""Robot trajectory (non-restrictive): alert the operator, stop if a collision is imminent."""

from __future__ import annotations

from typing import ClassVar, Literal

from paci_cli.behaviors.base import BehaviorSpec, Cost


class RobotTrajectoryNonRestrictiveBehavior(
    BehaviorSpec, title="behavior: robot_trajectory_non_restrictive"
):
    """Alert while an obstacle is near; stop and go when it comes within the reaction distance."""

    kind: Literal["robot_trajectory_non_restrictive"]
    controllers: ClassVar[tuple[str, ...]] = ("alert", "stop_and_go")
    default_costs: ClassVar[dict[str, Cost]] = {
        "alert": Cost(base=0.0, dist=0.05, delay=0.0),
        "stop_and_go": Cost(base=0.5, dist=0.0, delay=0.0),
    }


Spec = RobotTrajectoryNonRestrictiveBehavior
"""The name the registry looks the model up by."""
