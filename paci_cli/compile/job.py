"""What a technique gets to plan one segment, and what it gives back."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, NamedTuple

from paci_cli.plan.model import CandidateRef, StatsRef, ToolRef

if TYPE_CHECKING:
    from paci_cli.kin.collision import CollisionWorld
    from paci_cli.kin.retime import RetimeOptions, SampledTrajectory
    from paci_cli.kin.robot import FloatArray, RobotModel
    from paci_cli.spec.load import LoadedTask


@dataclass
class SegmentJob:
    """The inputs of planning one segment.

    Attributes:
        loaded: the task (scene, defaults, source positions).
        index: the segment's index in the task.
        robot: the robot model; world: it and the static scene.
        start: configuration the segment starts from [rad] (where the arm actually is).
        targets: the resolved configuration of each of the plan's targets, in order [rad].
        velocity_limits: [rad/s], acceleration_limits: [rad/s^2], scaling applied.
        planner: OMPL planner name; planning_budget: its budget [validity checks];
            planning_time: its wall-clock guard [s]; seed: its seed (> 0).
        retime: time-parameterisation options (sample step).
        gripper_width: the gripper's width when the segment starts [m], or None.
    """

    loaded: LoadedTask
    index: int
    robot: RobotModel
    world: CollisionWorld
    start: FloatArray
    targets: list[FloatArray]
    velocity_limits: FloatArray
    acceleration_limits: FloatArray
    planner: str
    planning_budget: int
    planning_time: float
    seed: int
    retime: RetimeOptions
    gripper_width: float | None = None
    stats: StatsRef = field(default_factory=StatsRef)


class PlannedSegment(NamedTuple):
    """A planned segment: its sampled trajectory, tool action and statistics."""

    trajectory: SampledTrajectory
    stats: StatsRef
    tool: ToolRef | None = None
    gripper_width: float | None = None
    candidates: tuple[CandidateRef, ...] = ()


class SegmentFailed(Exception):
    """A segment cannot be planned.

    Attributes:
        code: a diagnostic code (``no-path``, ``line-unreachable``, ...).
        message: what went wrong.
        loc: field path inside the segment's ``plan`` block.
        hint: how to fix it.
    """

    def __init__(
        self, code: str, message: str, loc: tuple[str | int, ...] = (), hint: str | None = None
    ) -> None:
        super().__init__(message)
        self.code = code
        self.message = message
        self.loc = loc
        self.hint = hint
