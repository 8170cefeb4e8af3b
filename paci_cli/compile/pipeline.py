"""Task → Plan: check, plan every segment, insert connections, retime, assemble the plan."""

from __future__ import annotations

import hashlib
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from paci_cli import __version__
from paci_cli.behaviors.base import BehaviorSpec
from paci_cli.errors import Diagnostic, PlanningError, TaskFileError, sort_diagnostics
from paci_cli.kin.collision import CollisionWorld
from paci_cli.kin.retime import RetimeOptions
from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.plan.model import (
    PLAN_FORMAT,
    PLAN_VERSION,
    BehaviorRef,
    CostRef,
    GripperRef,
    JointLimits,
    ObstacleRef,
    Plan,
    RobotRef,
    SegmentRef,
    SourceRef,
    TaskRef,
)
from paci_cli.spec.configurations import obstacle_shapes
from paci_cli.spec.load import LoadedTask
from paci_cli.spec.task import Segment
from paci_cli.spec.validation import check_task
from paci_cli.techniques._motion import MotionSpec, PlannedMotionSpec
from paci_cli.techniques.contract import PlannedSegment, SegmentFailed, SegmentJob
from paci_cli.techniques.services import trajectory_ref

ProgressCallback = Callable[[int, int, str], None]
"""Called after each segment with (segments done, segments in the task, id of the last one)."""


@dataclass(frozen=True, slots=True)
class CompileOptions:
    """Tunables of :func:`compile_task`.

    Attributes:
        seed: seed of every random choice (OMPL); the same task and seed give the same plan.
        step: sample step of the trajectories [s].
    """

    seed: int = 1
    step: float = 0.01

    def __post_init__(self) -> None:
        if self.seed < 0 or self.step <= 0:
            raise ValueError("seed must be >= 0 and step > 0")


def _segment_seed(seed: int, index: int, salt: int = 0) -> int:
    """A distinct positive OMPL seed per segment (and per connection: salt 1)."""
    digest = hashlib.sha256(f"{seed}:{index}:{salt}".encode()).digest()
    return int.from_bytes(digest[:4], "little") % 2_147_483_646 + 1


def _behavior_ref(spec: BehaviorSpec, loaded: LoadedTask) -> BehaviorRef:
    d = loaded.task.defaults
    distances = spec.distances(d.distances)
    predictor, horizon = spec.prediction(d.predictor, d.horizon)
    return BehaviorRef(
        kind=spec.kind,
        controllers=list(spec.controllers),
        costs={
            k: CostRef(base=c.base, dist=c.dist, delay=c.delay)
            for k, c in spec.cost_table().items()
        },
        reaction_distance=distances.reaction,
        inflation_radius=distances.inflation,
        emergency_distance=distances.emergency,
        alert_distance=distances.alert,
        replan_budget=spec.replan_budget or d.replan_budget,
        predictor=predictor,
        horizon=horizon,
    )


def _task_ref(loaded: LoadedTask) -> TaskRef:
    digest = hashlib.sha256()
    for display, path in loaded.chain:
        digest.update(display.encode() + b"\0")
        digest.update(path.read_bytes())
    return TaskRef(
        name=loaded.task.name,
        path=loaded.display,
        sha256=digest.hexdigest(),
        files=[display for display, _ in loaded.chain],
    )


def _robot_ref(loaded: LoadedTask, robot: RobotModel, home: FloatArray) -> RobotRef:
    g = robot.gripper
    return RobotRef(
        name=robot.name,
        sha256=robot.sha256,
        joint_names=robot.joint_names,
        tool_frame=robot.tool_frame,
        limits=JointLimits(
            lower=robot.lower.tolist(),
            upper=robot.upper.tolist(),
            velocity=robot.velocity_limits.tolist(),
            acceleration=robot.acceleration_limits.tolist(),
        ),
        velocity_scale=loaded.task.robot.velocity_scale,
        acceleration_scale=loaded.task.robot.acceleration_scale,
        home=home.tolist(),
        description=robot.description.model_dump(mode="json"),
        gripper=None
        if g is None
        else GripperRef(
            min_width=g.min_width, max_width=g.max_width, speed=g.speed, initial_width=g.max_width
        ),
    )


def _scales(job: SegmentJob) -> dict[str, float]:
    return {
        "velocity_scale": float(job.velocity_limits[0] / job.robot.velocity_limits[0]),
        "acceleration_scale": float(job.acceleration_limits[0] / job.robot.acceleration_limits[0]),
    }


class _Compiler:
    def __init__(self, loaded: LoadedTask, robot: RobotModel, options: CompileOptions) -> None:
        self.loaded = loaded
        self.robot = robot
        self.options = options
        self.world = CollisionWorld(robot, obstacle_shapes(loaded.task.scene))
        self.retime = RetimeOptions(step=options.step)
        self.problems: list[Diagnostic] = []
        self.timings = {"ik_s": 0.0, "planning_s": 0.0, "shortening_s": 0.0, "retiming_s": 0.0}

    def job(
        self, index: int, segment: Segment, start: FloatArray, targets: list[FloatArray], salt: int
    ) -> SegmentJob:
        task = self.loaded.task
        plan = segment.plan
        v_scale = task.robot.velocity_scale
        a_scale = task.robot.acceleration_scale
        if isinstance(plan, MotionSpec) and salt == 0:
            v_scale *= plan.velocity_scale
            a_scale *= plan.acceleration_scale
        planner, guard = task.defaults.planner, task.defaults.planning_time
        budget = task.defaults.planning_budget
        if isinstance(plan, PlannedMotionSpec) and salt == 0:
            planner = plan.planner or planner
            guard = plan.planning_time or guard
            budget = plan.planning_budget or budget
        return SegmentJob(
            loaded=self.loaded,
            index=index,
            robot=self.robot,
            world=self.world,
            start=start,
            targets=targets,
            velocity_limits=self.robot.velocity_limits * v_scale,
            acceleration_limits=self.robot.acceleration_limits * a_scale,
            planner=planner,
            planning_budget=budget,
            planning_time=guard,
            seed=_segment_seed(self.options.seed, index, salt),
            retime=self.retime,
        )

    def fail(self, index: int, error: SegmentFailed, segment: Segment, prefix: str = "") -> None:
        loc = ("segments", index, "plan", *error.loc)
        message = f"segment '{segment.id}'{prefix}: {error.message}"
        self.problems.append(self.loaded.diagnostic(loc, error.code, message, error.hint))

    def account(self, planned: PlannedSegment) -> None:
        for key in self.timings:
            self.timings[key] += getattr(planned.stats, key)


def compile_loaded(
    loaded: LoadedTask,
    options: CompileOptions | None = None,
    progress: ProgressCallback | None = None,
) -> Plan:
    """Compile a loaded task into a plan.

    Raises:
        TaskFileError: the task does not validate (every problem listed).
        PlanningError: segments cannot be planned (every failing segment listed).
    """
    from paci_cli.compile.connection import plan_connection

    options = options or CompileOptions()
    began = time.perf_counter()
    problems, resolution = check_task(loaded)
    problems = [p for p in problems if p.severity == "error"]  # warnings do not stop a compile
    if problems or resolution is None:
        raise TaskFileError(f"{loaded.display}: {len(problems)} problem(s)", problems)
    checked = time.perf_counter()
    robot = resolution.robot
    compiler = _Compiler(loaded, robot, options)
    task = loaded.task
    tolerance = task.defaults.connection_tolerance
    current = resolution.home
    width = robot.gripper.max_width if robot.gripper is not None else None
    out: list[SegmentRef] = []
    for index, segment in enumerate(task.segments):
        configs = resolution.segments[index]
        assert configs is not None  # every target resolved: there were no problems
        if width is not None:  # the fingers where the last open/close left them
            compiler.world.set_gripper_width(width)
        behavior = _behavior_ref(segment.behavior, loaded)
        source = loaded.mark("segments", index)
        explicit_start = segment.plan.start_target() is not None
        start = configs.start if explicit_start else current
        if explicit_start and float(np.max(np.abs(configs.start - current))) > tolerance:
            job = compiler.job(index, segment, current, [configs.start], salt=1)
            try:
                planned = plan_connection(job)
            except SegmentFailed as exc:
                compiler.fail(index, exc, segment, " (connection to its start)")
            else:
                compiler.account(planned)
                connection_spec = task.defaults.connection_behavior or segment.behavior
                out.append(
                    SegmentRef(
                        index=len(out),
                        id=f"connect-{segment.id}",
                        kind="connection",
                        technique="user_defined",
                        source=SourceRef(file=source.file, line=source.line, col=source.col),
                        behavior=_behavior_ref(connection_spec, loaded),
                        trajectory=trajectory_ref(planned, options.step),
                        nominal_duration=planned.trajectory.duration,
                        stats=planned.stats,
                        **_scales(job),
                    )
                )
        job = compiler.job(index, segment, start, configs.targets, salt=0)
        job.gripper_width = width
        try:
            planned = segment.plan.plan(job)
        except SegmentFailed as exc:
            compiler.fail(index, exc, segment)
            current = configs.end
        else:
            compiler.account(planned)
            current = planned.trajectory.q[-1]
            if planned.gripper_width is not None:  # motions keep the width they started with
                width = planned.gripper_width
            wait = planned.tool is not None and planned.tool.action == "wait"
            out.append(
                SegmentRef(
                    index=len(out),
                    id=segment.id,
                    kind="motion" if segment.plan.moves else "tool",
                    technique=segment.plan.technique,
                    source=SourceRef(file=source.file, line=source.line, col=source.col),
                    behavior=behavior,
                    trajectory=trajectory_ref(planned, options.step),
                    tool=planned.tool,
                    nominal_duration=0.0 if wait else planned.trajectory.duration,
                    stats=planned.stats,
                    candidates=list(planned.candidates),
                    **_scales(job),
                )
            )
        if progress is not None:
            progress(index + 1, len(task.segments), segment.id)
    if compiler.problems:
        diagnostics = sort_diagnostics(compiler.problems)
        raise PlanningError(f"{len(diagnostics)} segment(s) cannot be planned", diagnostics)
    finished = time.perf_counter()
    timings = {
        "check_s": checked - began,
        **compiler.timings,
        "total_s": finished - began,
    }
    return Plan(
        format=PLAN_FORMAT,
        version=PLAN_VERSION,
        paci_version=__version__,
        seed=options.seed,
        task=_task_ref(loaded),
        robot=_robot_ref(loaded, robot, resolution.home),
        scene=[
            ObstacleRef(
                name=s.name,
                kind=s.kind,
                dims=list(s.dims),
                translation=list(s.translation),
                quaternion=list(s.quaternion),
            )
            for s in obstacle_shapes(task.scene)
        ],
        segments=out,
        timings=timings,
    )
