"""The task file model: the user's program of segments (DESIGN §3, docs/task-file.md)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any, Literal, Union

from pydantic import Field, field_validator
from pydantic_core import PydanticCustomError

from paci_cli.behaviors import BEHAVIORS
from paci_cli.behaviors.base import BehaviorSpec, Horizon
from paci_cli.formats.common import (
    FiniteFloat,
    Identifier,
    JointVector,
    PlanningBudget,
    PositiveFloat,
    Scale,
    StrictModel,
)
from paci_cli.formats.distances import SafetyDistances
from paci_cli.formats.geometry import Scene
from paci_cli.formats.planners import PlannerName
from paci_cli.techniques import TECHNIQUES
from paci_cli.techniques.base import TechniqueSpec

TASK_FILE_VERSION = 1


class Units(StrictModel):
    """Units of the file: ``angles`` (joint values, rpy, joint limits) in ``rad`` or ``deg``."""

    angles: Literal["rad", "deg"] = "rad"


class Gripper(StrictModel):
    """The gripper of a URDF robot: opening range [m], speed [m/s], the finger joints it drives."""

    min_width: Annotated[float, Field(ge=0.0, allow_inf_nan=False)] = 0.0
    max_width: PositiveFloat
    speed: PositiveFloat
    joints: list[Identifier] = Field(default_factory=list)
    """URDF finger joints set to ``joint_offset + joint_per_width * width`` (mimics follow)."""
    joint_per_width: FiniteFloat = 0.5
    """Finger joint value per metre of opening (0.5: two fingers, each moving half the width)."""
    joint_offset: FiniteFloat = 0.0


class UrdfRobot(StrictModel):
    """A robot given by a URDF file (paths relative to the task file's folder)."""

    urdf: Annotated[str, Field(min_length=1)]
    srdf: str | None = None
    """SRDF whose ``disable_collisions`` entries remove self-collision pairs."""
    tool_frame: Identifier
    acceleration_limits: JointVector
    """Joint acceleration limits (file's angle unit per s^2); URDF has none."""
    velocity_limits: JointVector | None = None
    """Overrides the URDF's joint velocity limits (file's angle unit per s)."""
    gripper: Gripper | None = None
    group: Identifier | None = None
    """SRDF group of the planning joints (when ``robot.joints`` is not given)."""
    fixed: dict[Identifier, FiniteFloat] = Field(default_factory=dict)
    """Values (rad or m) of joints outside the planning group; 0 when not given."""
    collision: Literal["convex", "mesh"] = "convex"
    """``convex``: collision meshes replaced by their convex hulls (fast); ``mesh``: as they are."""


class RobotSpec(StrictModel):
    """Which robot, its home configuration and global speed scaling."""

    model: Identifier | UrdfRobot = "edo"
    """A built-in model name (``edo``) or ``{urdf: ...}``."""
    home: JointVector | None = None
    """Home configuration (file's angle unit); the model's own when omitted."""
    joints: Annotated[list[Identifier], Field(min_length=1)] | None = None
    """Planning joints of a URDF robot, in chain order; others are fixed or the gripper's."""
    package_dirs: list[Annotated[str, Field(min_length=1)]] = Field(default_factory=list)
    """Folders (relative to the task file) that ``package://`` mesh paths resolve from first."""
    velocity_scale: Scale = 1.0
    acceleration_scale: Scale = 1.0


def _technique_union() -> Any:
    members = tuple(entry.value for entry in TECHNIQUES)
    return Annotated[Union[members], Field(discriminator="technique")]  # noqa: UP007


def _behavior_union() -> Any:
    members = tuple(entry.value for entry in BEHAVIORS)
    return Annotated[Union[members], Field(discriminator="kind")]  # noqa: UP007


def _known_predictor(name: str, key: str | None = None) -> str:
    """Refuse a predictor name no module registers (``key``: the field, for a nested check)."""
    from paci_cli.human.prediction import PREDICTORS
    from paci_cli.registry import did_you_mean

    if name in PREDICTORS:
        return name
    close = did_you_mean(name, PREDICTORS.kinds())
    raise PydanticCustomError(
        "unknown-predictor",
        "unknown predictor '{name}' (known: {known})",
        {
            "name": name,
            "known": ", ".join(PREDICTORS.kinds()),
            "hint": f"did you mean '{close}'?" if close else None,
            **({"key": key} if key else {}),
        },
    )


TechniqueUnion = _technique_union()
BehaviorUnion = _behavior_union()


class Defaults(StrictModel):
    """Values every segment takes unless it overrides them."""

    reaction_distance: PositiveFloat = 0.15
    """t [m]: the robot reacts (stops) when the separation drops to it."""
    inflation_radius: PositiveFloat = 0.10
    """R [m]: clearance that replanned paths keep from the obstacle; d = t - R must be > 0."""
    emergency_distance: PositiveFloat = 0.03
    """[m]: below this separation the fail-safe takes over."""
    alert_distance: PositiveFloat = 0.30
    """[m]: the alert controller sounds within this separation."""
    planner: PlannerName = "RRTConnect"
    planning_budget: PlanningBudget = 20_000
    """Validity checks a planner may spend on one motion [-]: planners stop on work, so the
    same task and seed give the same plan on any machine."""
    replan_budget: PlanningBudget = 2_000
    """Validity checks one online replan/reconnect attempt may spend [-]."""
    planning_time: PositiveFloat = 60.0
    """Wall-clock guard of one planner call [s]: a planner still running then fails the
    compile with an error (it never shortens a search silently)."""
    connection_tolerance: PositiveFloat = 1e-3
    """[rad]: segments whose ends differ by more than this get a connection segment."""
    if TYPE_CHECKING:
        connection_behavior: BehaviorSpec | None = None
    else:
        connection_behavior: BehaviorUnion | None = None
    """Behaviour of inserted connection segments; by default that of the next segment."""
    predictor: str = "none"
    """Predictor of the human's motion the distances are measured on: ``none`` (as sensed),
    ``constant_velocity``, ``kalman`` (or one a package adds); see docs/prediction.md."""
    horizon: Horizon = 0.0
    """[s]: switching and stop decisions use the minimum separation over the predicted motion
    this far ahead (0: the sensed separation, as without prediction)."""

    @field_validator("predictor")
    @classmethod
    def _predictor(cls, name: str) -> str:
        return _known_predictor(name)

    @field_validator("connection_behavior")
    @classmethod
    def _connection_predictor(cls, value: BehaviorSpec | None) -> BehaviorSpec | None:
        if value is not None and value.predictor is not None:
            _known_predictor(value.predictor, "predictor")
        return value

    @field_validator("connection_behavior", mode="before")
    @classmethod
    def _connection_shorthand(cls, value: Any) -> Any:
        return {"kind": value} if isinstance(value, str) else value

    @property
    def distances(self) -> SafetyDistances:
        """The default safety distances as the one type the rest of paci uses [m]."""
        return SafetyDistances.of(self)


class Segment(StrictModel):
    """One subtask: an offline planning technique and an online behaviour."""

    id: Identifier
    description: str | None = None
    if TYPE_CHECKING:  # the static view: the families' base classes
        plan: TechniqueSpec
        behavior: BehaviorSpec
    else:  # the runtime view: discriminated unions of every registered kind
        plan: TechniqueUnion
        behavior: BehaviorUnion

    @field_validator("behavior", mode="before")
    @classmethod
    def _shorthand(cls, value: Any) -> Any:
        """Accept ``behavior: limited_time_stop`` for ``behavior: {kind: limited_time_stop}``."""
        return {"kind": value} if isinstance(value, str) else value

    @field_validator("behavior")
    @classmethod
    def _behavior_predictor(cls, value: BehaviorSpec) -> BehaviorSpec:
        if value.predictor is not None:
            _known_predictor(value.predictor, "predictor")
        return value


class Task(StrictModel):
    """A task file: robot, scene, defaults and the ordered segments."""

    version: Literal[1]
    name: Annotated[str, Field(min_length=1)]
    description: str | None = None
    extends: str | None = None
    """Parent task file this one overrides (already merged in a loaded task)."""
    units: Units = Units()
    robot: RobotSpec = RobotSpec()
    scene: Scene = Scene()
    defaults: Defaults = Defaults()
    segments: Annotated[list[Segment], Field(min_length=1)]


def angle_scale(units: Units) -> float:
    """Radians per unit of the file's angles."""
    return 3.141592653589793 / 180.0 if units.angles == "deg" else 1.0


__all__ = [
    "Defaults",
    "FiniteFloat",
    "Gripper",
    "RobotSpec",
    "Segment",
    "Task",
    "Units",
    "UrdfRobot",
    "angle_scale",
]
