"""The compiled plan (docs/plan-format.md): what ``paci compile`` writes and ``paci run`` reads."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, SerializerFunctionWrapHandler, model_serializer

from paci_cli.formats.distances import SafetyDistances

PLAN_FORMAT = "paci-plan"
PLAN_VERSION = 1


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class SourceRef(_Model):
    """Where a segment was written in the task files (``file:line:col``)."""

    file: str
    line: int
    col: int


class TaskRef(_Model):
    """The task the plan was compiled from."""

    name: str
    path: str
    sha256: str
    """sha256 of the task file and of every file it extends, in order."""
    files: list[str]


class JointLimits(_Model):
    """Joint limits of the robot, unscaled [rad, rad/s, rad/s^2]."""

    lower: list[float]
    upper: list[float]
    velocity: list[float]
    acceleration: list[float]


class GripperRef(_Model):
    """The gripper: opening range [m], finger speed [m/s], width at the start of the task [m]."""

    min_width: float
    max_width: float
    speed: float
    initial_width: float


class RobotRef(_Model):
    """The robot the plan is for; ``run`` refuses a plan whose robot does not match."""

    name: str
    sha256: str
    joint_names: list[str]
    tool_frame: str
    limits: JointLimits
    velocity_scale: float
    acceleration_scale: float
    home: list[float]
    gripper: GripperRef | None
    description: dict[str, object]
    """The robot description the plan was compiled with (``run`` loads the robot from it)."""


class ObstacleRef(_Model):
    """A static obstacle of the resolved scene (base frame; quaternion x, y, z, w)."""

    name: str
    kind: Literal["box", "cylinder", "sphere", "capsule"]
    dims: list[float]
    translation: list[float]
    quaternion: list[float]


class CostRef(_Model):
    """Coefficients of one controller's cost: base [-], dist [m], delay [1/s]."""

    base: float
    dist: float
    delay: float

    def evaluate(self, inverse_distance: float, delay: float) -> float:
        """Paper Eq. 1: C_base + C_dist / distance + C_delay · delay.

        Args:
            inverse_distance: 1 / separation [1/m] (0 with nobody sensed).
            delay: time stopped by an obstacle in this segment [s].
        """
        return self.base + self.dist * inverse_distance + self.delay * delay


class BehaviorRef(_Model):
    """A segment's resolved behaviour: controllers, full cost table and distances [m]."""

    kind: str
    controllers: list[str]
    costs: dict[str, CostRef]
    reaction_distance: float
    inflation_radius: float
    emergency_distance: float
    alert_distance: float
    replan_budget: int = 2_000
    """Validity checks one online planning attempt may spend [-]."""
    predictor: str = "none"
    """Predictor of the human's motion the distances are measured on (``none``: as sensed)."""
    horizon: float = 0.0
    """How far ahead the predicted separation looks [s] (0: no prediction)."""

    @model_serializer(mode="wrap")
    def _without_unused_prediction(self, handler: SerializerFunctionWrapHandler) -> Any:
        """Leave the prediction fields out while unused: plans without one keep their bytes."""
        data = handler(self)
        if isinstance(data, dict):
            if data.get("predictor") == "none":
                data.pop("predictor")
            if data.get("horizon") == 0.0:
                data.pop("horizon")
        return data

    @property
    def distances(self) -> SafetyDistances:
        """The four distances as the one type the rest of paci uses [m]."""
        return SafetyDistances.of(self)


class TrajectoryRef(_Model):
    """Samples at a fixed step; the first and last at rest."""

    step: float
    t: list[float]
    q: list[list[float]]
    qd: list[list[float]]
    qdd: list[list[float]]


class ToolRef(_Model):
    """A tool action: the gripper width before and after [m], or a wait."""

    action: Literal["open", "close", "wait"]
    width_before: float | None = None
    width_after: float | None = None
    message: str | None = None


class StatsRef(_Model):
    """How a segment was planned.

    Lengths in rad (joint space). ``straight_line``: the direct motion was free and no planner
    ran. The measured times [s] (``ik_s`` … ``retiming_s``) are diagnostics of this compile:
    they are kept in memory for the timing table but never written, so that the same task and
    seed give the same plan file byte for byte.
    """

    planner: str | None = None
    straight_line: bool = False
    validity_checks: int = 0
    ik_s: float = Field(default=0.0, exclude=True)
    planning_s: float = Field(default=0.0, exclude=True)
    shortening_s: float = Field(default=0.0, exclude=True)
    retiming_s: float = Field(default=0.0, exclude=True)
    path_length: float = 0.0
    straight_length: float = 0.0


class CandidateRef(_Model):
    """One candidate path of a human_occupancy_volumes segment (docs/hov.md).

    ``threshold``: volumes with probability at least this were avoided (None: none avoided);
    ``duration`` T_k [s]; ``interference`` π_k with its ``pi_lower``/``pi_upper`` bounds;
    ``delay`` D_k [s]; ``expected`` T_k + π_k D_k [s]; ``path_length`` [rad]; ``chosen``.
    """

    threshold: float | None
    feasible: bool
    reason: str = ""
    duration: float = 0.0
    interference: float = 0.0
    pi_lower: float = 0.0
    pi_upper: float = 0.0
    delay: float = 0.0
    expected: float = 0.0
    path_length: float = 0.0
    chosen: bool = False
    trajectory: TrajectoryRef | None = None
    """The candidate's trajectory (for ``paci hov check``)."""
    distinct: bool = True
    """False: the same path as an earlier candidate (``reason`` names it)."""
    stops: float = 0.0
    """Predicted time at rest, held by the operator [s] (mean over the building traces)."""
    detours: float = 0.0
    """Predicted time lost to detours, stopping and restarting [s]."""
    detour_probability: float = 0.0
    """Predicted fraction of executions that go around the operator."""
    swept_probability: float = 0.0
    """Probability that the operator occupies the cells the path sweeps during the segment."""


class SegmentRef(_Model):
    """One segment of the plan, in execution order."""

    index: int
    id: str
    kind: Literal["motion", "tool", "connection"]
    technique: str
    source: SourceRef
    behavior: BehaviorRef
    trajectory: TrajectoryRef
    tool: ToolRef | None = None
    nominal_duration: float
    """[s]; 0 for a wait, which ends on the operator's confirmation."""
    velocity_scale: float = 1.0
    """Effective scale (global × segment) on the velocity limits the trajectory keeps."""
    acceleration_scale: float = 1.0
    """Effective scale (global × segment) on the acceleration limits the trajectory keeps."""
    stats: StatsRef = Field(default_factory=StatsRef)
    candidates: list[CandidateRef] = Field(default_factory=list)
    """For human_occupancy_volumes segments: every candidate and the numbers behind the choice."""

    @property
    def is_wait(self) -> bool:
        """A wait for the operator's confirmation (tool_operation ``wait``)."""
        return self.tool is not None and self.tool.action == "wait"


class Plan(_Model):
    """A compiled plan file."""

    format: Literal["paci-plan"]
    version: int
    paci_version: str
    seed: int
    task: TaskRef
    robot: RobotRef
    scene: list[ObstacleRef]
    segments: list[SegmentRef]
    timings: dict[str, float] = Field(default_factory=dict, exclude=True)
    """Compile time per stage [s]: load, resolve, ik, planning, shortening, retiming, total
    (diagnostics of this compile: not written to the plan file)."""
    content_sha256: str = ""
    """sha256 of the plan without this field; a reader refuses a plan that does not match."""
