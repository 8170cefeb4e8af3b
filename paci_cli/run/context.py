"""What the segments and controllers of one run share: robot, scene, limits, settings, events."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field, replace
from typing import Any

from paci_cli.backends.base import RobotBackend
from paci_cli.human.sensor import SensorReading
from paci_cli.kin.collision import CapsuleSet, ObstacleShape
from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.run.latency import MEASURED_CHECK_COST, LatencyModel
from paci_cli.run.replanning import OnlinePlanning, Work


@dataclass
class RunDiagnostics:
    """Wall-clock measurements of a run (benchmarks, ``--verbose``): never in its results.

    Attributes:
        planning: (kind, succeeded, wall time [s]) of every online planning attempt.
        cycle_times: wall time of every control cycle [s].
        planned_cycles: indices of the cycles in which an online plan was computed.
        rested_cycles: cycles that kept the robot at rest the short way (``shortcut_rest``).
        held_cycles: of those, the cycles run at once (``fast_forward``, :mod:`paci_cli.run.hold`).
    """

    planning: list[tuple[str, bool, float]] = field(default_factory=list)
    cycle_times: list[float] = field(default_factory=list)
    planned_cycles: list[int] = field(default_factory=list)
    rested_cycles: int = 0
    held_cycles: int = 0


@dataclass
class RunContext:
    """What the segments and controllers share during a run.

    Attributes:
        robot, static: the robot model and the scene's obstacles.
        backend: where the commands go.
        velocity_limits, acceleration_limits: the robot's [rad/s], [rad/s²].
        step: control period [s]. seed: of the online planners.
        online_planning: the online planner's settings; planning_budget: ``--planning-budget``
            (``None``: each segment's own).
        reading: the latest sensor reading. latency_model: simulated planning durations.
        noise_allowance: how much closer than a detour's inflation the sensed human may seem
            before it counts as a virtual collision [m] (the sensor noise moves capsule ends).
        emit: where events go (the loop's observers).
    """

    robot: RobotModel
    static: list[ObstacleShape]
    backend: RobotBackend
    velocity_limits: FloatArray
    acceleration_limits: FloatArray
    step: float
    seed: int
    online_planning: OnlinePlanning
    planning_budget: int | None
    reading: SensorReading
    latency_model: LatencyModel = field(default_factory=LatencyModel)
    noise_allowance: float = 0.005
    diagnostics: RunDiagnostics = field(default_factory=RunDiagnostics)
    detours: list[tuple[str, CapsuleSet, float, FloatArray]] = field(default_factory=list)
    """(segment id, capsules sensed at planning, inflation kept [m], new path q) per detour."""
    cycle: int = 0
    shortcut_rest: bool = True
    """Cycles of a robot held at rest skip what cannot change them (same results)."""
    events: list[dict[str, Any]] = field(default_factory=list)
    listeners: list[Any] = field(default_factory=list)
    """Observers with an ``event(record)`` method, told of every event as it happens."""
    _budgets: dict[int, OnlinePlanning] = field(default_factory=dict, repr=False)

    def online_with(self, budget: int) -> OnlinePlanning:
        """The online planner's settings with ``budget`` validity checks, one object per budget."""
        settings = self._budgets.get(budget)
        if settings is None:
            settings = self._budgets[budget] = replace(self.online_planning, budget=budget)
        return settings

    def emit(self, kind: str, t: float, segment: str, **fields: Any) -> None:
        """Record an event: ``{time, segment, type, ...}``."""
        record = {"time": round(t, 4), "segment": segment, "type": kind, **fields}
        self.events.append(record)
        for listener in self.listeners:
            listener.event(record)

    def planning_latency(self, work: Work) -> float:
        """Simulated duration of an online planning attempt that did ``work`` [s]."""
        fixed = self.online_planning.latency
        if fixed is not None:
            return fixed
        return self.latency_model.latency(work.checks, work.gridpoints)

    def plan_seed(self, segment: int, attempt: int) -> int:
        """A distinct positive OMPL seed per online planning attempt."""
        digest = hashlib.sha256(f"run:{self.seed}:{segment}:{attempt}".encode()).digest()
        return int.from_bytes(digest[:4], "little") % 2_147_483_646 + 1


def latency_model(robot: RobotModel, static: list[ObstacleShape]) -> LatencyModel:
    """The robot's model of simulated planning durations (:meth:`LatencyModel.for_robot`).

    The robot's collision pairs (a collision world built to count them) only for a robot
    without a measured check cost.
    """
    if robot.name in MEASURED_CHECK_COST:
        return LatencyModel.for_robot(robot.name, 0)
    from paci_cli.kin.collision import CollisionWorld

    return LatencyModel.for_robot(
        robot.name, len(CollisionWorld(robot, static).geometry.collisionPairs)
    )
