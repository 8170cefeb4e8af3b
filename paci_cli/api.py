"""The library surface of paci: what the CLI (and users' scripts) call.

Functions here never print and never exit; they return results or raise :class:`PaciError`.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from paci_cli.errors import Diagnostic, TaskFileError, sort_diagnostics
from paci_cli.spec.load import LoadedTask, load_task

if TYPE_CHECKING:
    from paci_cli.plan.model import Plan


@dataclass
class ValidationReport:
    """The outcome of validating one task file.

    Attributes:
        file: the file as named by the user.
        diagnostics: every problem found, sorted by position.
        loaded: the loaded task when its schema was valid (semantic problems may remain).
    """

    file: str
    diagnostics: list[Diagnostic] = field(default_factory=list)
    loaded: LoadedTask | None = None

    @property
    def ok(self) -> bool:
        """True when no error was found."""
        return not any(d.severity == "error" for d in self.diagnostics)


def validate_task_file(
    path: Path, display: str | None = None, kinematics: bool = True
) -> ValidationReport:
    """Check a task file: YAML, schema, references, distances, limits, reachability, collisions.

    The last three (joint limits, IK reachability and collision of every target) run only
    with ``kinematics``, since they load the robot model.

    Args:
        path: the task file.
        display: the name to report it by (defaults to ``str(path)``).
        kinematics: also load the robot model and check every configuration.
    """
    from paci_cli.spec.validation import check_task

    name = display if display is not None else str(path)
    report = ValidationReport(name)
    try:
        loaded = load_task(path, name)
    except TaskFileError as exc:
        report.diagnostics = sort_diagnostics(exc.diagnostics)
        return report
    report.loaded = loaded
    report.diagnostics = check_task(loaded, kinematics)[0]
    return report


def task_schema() -> dict[str, Any]:
    """The JSON Schema of the task file."""
    from paci_cli.spec.task import Task

    schema = Task.model_json_schema()
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        **schema,
        "title": "paci task file",
        "description": "A paci task: robot, scene, defaults and segments (docs/task-file.md).",
    }


def write_schemas(folder: Path) -> list[Path]:
    """Write every JSON Schema paci publishes into ``folder``; return the files written."""
    from paci_cli.io import atomic_write_text

    folder.mkdir(parents=True, exist_ok=True)
    target = folder / "task.schema.json"
    atomic_write_text(target, json.dumps(task_schema(), indent=2, sort_keys=True) + "\n")
    return [target]


@dataclass(frozen=True)
class KindInfo:
    """One registered kind, for ``paci kinds``."""

    family: str
    kind: str
    doc: str


def list_kinds() -> list[KindInfo]:
    """Every registered technique, behaviour, controller and robot model."""
    from paci_cli.behaviors import BEHAVIORS
    from paci_cli.controllers import CONTROLLERS
    from paci_cli.robots import BUILTIN_ROBOTS
    from paci_cli.techniques import TECHNIQUES

    out: list[KindInfo] = []
    for family, registry in (
        ("technique", TECHNIQUES),
        ("behavior", BEHAVIORS),
        ("controller", CONTROLLERS),
        ("robot", BUILTIN_ROBOTS),
    ):
        out += [KindInfo(family, e.kind, e.doc) for e in registry]
    return out


def compile_task(
    path: Path,
    out: Path | None = None,
    seed: int = 1,
    step: float = 0.01,
    display: str | None = None,
    progress: Callable[[int, int, str], None] | None = None,
) -> Plan:
    """Compile a task file into a plan; write it atomically to ``out`` when given.

    Args:
        path: the task file.
        out: where to write the plan (nothing is written if compilation fails).
        seed: seed of the planners; the same task and seed give the same trajectories.
        step: trajectory sample step [s].
        display: name of the task file in diagnostics.
        progress: called after each segment with (done, total, segment id).

    Raises:
        TaskFileError: the task does not validate.
        PlanningError: segments cannot be planned.
    """
    from paci_cli.compile.pipeline import CompileOptions, compile_loaded
    from paci_cli.plan.io import seal, write_plan

    loaded = load_task(path, display if display is not None else str(path))
    plan = compile_loaded(loaded, CompileOptions(seed=seed, step=step), progress)
    if out is not None:
        write_plan(plan, out)
    return seal(plan)


def read_plan(path: Path, display: str | None = None) -> Plan:
    """Read and check a plan file (format, version, schema, integrity)."""
    from paci_cli.plan.io import read_plan as _read

    return _read(path, display)


def robot_for_plan(plan: Plan, display: str) -> Any:
    """Load the robot a plan was compiled for; refuse it if the model changed since."""
    from paci_cli.errors import RobotModelError
    from paci_cli.kin.robot import load_robot
    from paci_cli.plan.io import check_robot
    from paci_cli.robots import RobotDescription

    try:
        robot = load_robot(RobotDescription.model_validate(plan.robot.description))
    except RobotModelError as exc:
        from paci_cli.errors import PlanFileError

        raise PlanFileError(str(exc), [Diagnostic(display, 0, 0, "plan-file", str(exc))]) from None
    check_robot(plan, robot.name, robot.sha256, display)
    return robot


def run_plan_files(
    plan_path: Path,
    trace_path: Path,
    out: Path | None,
    options: Any = None,
    sensor_options: Any = None,
    on_cycle: Any = None,
) -> Any:
    """Run a plan file against a trace file; write the run directory ``out`` when given.

    Returns:
        The :class:`paci_cli.run.loop.RunResult`.

    Raises:
        PlanFileError, TraceFileError: bad inputs (nothing is run).
    """
    from paci_cli.backends.sim import SimBackend
    from paci_cli.human.sensor import EmulatedSensor, SensorOptions
    from paci_cli.human.trace import load_trace
    from paci_cli.run.loop import RunOptions, run_plan
    from paci_cli.run.recorder import RunRecorder

    plan = read_plan(plan_path, str(plan_path))
    robot = robot_for_plan(plan, str(plan_path))
    trace = load_trace(trace_path, str(trace_path))
    sensor = EmulatedSensor(trace, sensor_options or SensorOptions())
    recorder = RunRecorder(out, robot.joint_names) if out is not None else None
    return run_plan(
        plan,
        robot,
        sensor,
        trace.estops(),
        trace.confirms(),
        SimBackend(),
        options or RunOptions(),
        recorder,
        on_cycle,
    )


def synthesize_trace(plan_path: Path, out: Path, obstruction: Any = None, **settings: Any) -> int:
    """Write a synthetic trace for a plan (see :mod:`paci_cli.human.synth`); return its rows."""
    from paci_cli.human.synth import synthesize
    from paci_cli.human.trace import write_trace

    plan = read_plan(plan_path, str(plan_path))
    robot = robot_for_plan(plan, str(plan_path))
    rows = synthesize(plan, robot, obstruction, **settings)
    write_trace(out, rows)
    return len(rows)
