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
    from paci_cli.run.directory import RunDirectory
    from paci_cli.run.summary import RunSummary
    from paci_cli.sweep.executors import Executor
    from paci_cli.sweep.study import SweepOptions, SweepResult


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


def file_schemas() -> dict[str, dict[str, Any]]:
    """The JSON Schema of every file paci reads or writes, by file name."""
    from pydantic import TypeAdapter

    from paci_cli.human.occupancy import VolumeFile
    from paci_cli.plan.model import Plan
    from paci_cli.run.summary import RunSummary

    draft = "https://json-schema.org/draft/2020-12/schema"
    return {
        "task.schema.json": task_schema(),
        "volumes.schema.json": {
            "$schema": draft,
            **TypeAdapter(VolumeFile).json_schema(),
            "title": "paci occupancy volumes",
        },
        "plan.schema.json": {
            "$schema": draft,
            **Plan.model_json_schema(),
            "title": "paci compiled plan",
            "description": "What paci compile writes (docs/plan-format.md).",
        },
        "run-summary.schema.json": {
            "$schema": draft,
            **RunSummary.model_json_schema(by_alias=True),
            "title": "paci run summary",
            "description": "summary.json of a run directory (docs/online.md).",
        },
    }


def write_schemas(folder: Path) -> list[Path]:
    """Write the JSON Schemas of paci's files (task, volumes, plan, run summary) into ``folder``."""
    from paci_cli.io import atomic_write_text

    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name, schema in file_schemas().items():
        target = folder / name
        atomic_write_text(target, json.dumps(schema, indent=2, sort_keys=True) + "\n")
        written.append(target)
    return written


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
    from paci_cli.io import check_output_file
    from paci_cli.plan.io import seal, write_plan

    if out is not None:
        check_output_file(out)  # before any work: an output name that is a folder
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
    from paci_cli.plan.robot import robot_for_plan as _robot

    return _robot(plan, display)


def run_plan_files(
    plan_path: Path,
    trace_path: Path | None,
    out: Path | None,
    options: Any = None,
    sensor_options: Any = None,
    on_cycle: Any = None,
) -> Any:
    """Run a plan file against a trace file; write the run directory ``out`` when given.

    Without a trace (``trace_path`` ``None``) the cell is empty: no person is sensed.

    Returns:
        The :class:`paci_cli.run.loop.RunResult`.

    Raises:
        PlanFileError, TraceFileError: bad inputs (nothing is run).
    """
    from paci_cli.human.sensor import SensorOptions
    from paci_cli.human.trace import load_trace
    from paci_cli.run.loop import simulate
    from paci_cli.run.recorder import RunRecorder

    plan = read_plan(plan_path, str(plan_path))
    robot = robot_for_plan(plan, str(plan_path))
    if trace_path is None:
        from paci_cli.human.trace import HumanTrace

        trace = HumanTrace(parts={}, events=[], duration=0.0, source="")
    else:
        trace = load_trace(trace_path, str(trace_path))
    recorder = RunRecorder(out, robot.joint_names) if out is not None else None
    try:
        return simulate(
            plan, robot, trace, sensor_options or SensorOptions(), options, recorder, on_cycle
        )
    finally:
        if recorder is not None:
            recorder.discard()  # a run that failed leaves no staging folder behind


def read_run_summary(folder: Path) -> RunSummary:
    """The summary of a run directory, checked (see :mod:`paci_cli.run.directory`)."""
    from paci_cli.run.directory import read_summary

    if not folder.is_dir():
        from paci_cli.errors import UserError

        raise UserError(
            f"not a run directory: {folder}",
            [Diagnostic(str(folder), 0, 0, "run-dir", f"no such folder: {folder}")],
        )
    return read_summary(folder)


def read_run(folder: Path) -> RunDirectory:
    """A run directory read back and checked: summary, events, telemetry."""
    from paci_cli.run.directory import read_run_directory

    return read_run_directory(folder)


def synthesize_trace(plan_path: Path, out: Path, obstruction: Any = None, **settings: Any) -> int:
    """Write a synthetic trace for a plan (see :mod:`paci_cli.human.synth`); return its rows."""
    from paci_cli.human.synth import synthesize
    from paci_cli.human.trace import write_trace

    plan = read_plan(plan_path, str(plan_path))
    robot = robot_for_plan(plan, str(plan_path))
    rows = synthesize(plan, robot, obstruction, **settings)
    write_trace(out, rows)
    return len(rows)


def run_sweep(
    plan_path: Path,
    out: Path,
    options: SweepOptions,
    executor: Executor | None = None,
    on_row: Callable[[dict[str, Any], int, int], None] | None = None,
) -> SweepResult:
    """Run a parameter study (see :mod:`paci_cli.sweep.study`); write results, summary, plot.

    Rows are appended to ``out/results.csv`` as executions finish; with ``options.resume``
    the finished executions of the same sweep are kept (another sweep's folder is refused).
    Interrupted (KeyboardInterrupt), it keeps every finished row, writes the summary of what is
    done, and re-raises.

    Raises:
        UserError: bad grid, segments, human, resume folder, or a grid point a task file would
            refuse.
    """
    from paci_cli.sweep.study import run_study

    return run_study(plan_path, out, options, executor, on_row)


def make_report(
    runs: list[Path], out: Path, segment: str | None = None, plan_path: Path | None = None
) -> list[Path]:
    """Plots of runs (Fig. 8, Fig. 9, separation), 3D replays (with the plan) and index.html.

    Returns:
        The files written.
    """
    from paci_cli.report import figures
    from paci_cli.report.page import index_html

    data = [figures.read_run(r) for r in runs]
    names = [d.name for d in data]
    if len(set(names)) != len(names):  # runs of the same folder name in different places
        for k, d in enumerate(data):
            d.name = f"{k + 1}-{d.name}"
    if segment is not None:
        figures.check_segment(data, segment)  # before anything is written
    out.mkdir(parents=True, exist_ok=True)
    images = [figures.cumulative_time(data, out / "cumulative_time.png")]
    chosen = segment or figures.busiest_segment(data)
    for d in data:
        if chosen:
            images.append(figures.controller_costs(d, chosen, out / f"costs_{d.name}.png"))
        images.append(figures.separation(d, out / f"separation_{d.name}.png"))
    replays: list[Path] = []
    if plan_path is not None:
        from paci_cli.report.replay import replay_html

        plan = read_plan(plan_path, str(plan_path))
        robot = robot_for_plan(plan, str(plan_path))
        for d in data:
            replays.append(replay_html(d, plan, robot, out / f"replay_{d.name}.html"))
    page = index_html(data, images, replays, out / "index.html", chosen)
    return [*images, *replays, page]


def send_to_edo(
    source: Path,
    host: str | None,
    port: int = 9090,
    plan_path: Path | None = None,
    speed: int = 100,
    segments: str | None = None,
    resolution: int = 5,
    record: Path | None = None,
    dry_run: bool = False,
    confirm: Callable[[str], None] | None = None,
    before_moving: Callable[[int], None] | None = None,
    heartbeat: bool = False,
    on_step: Callable[[int, int, Any], None] | None = None,
    options: Any = None,
    timeline: list[tuple[str, float]] | None = None,
) -> int:
    """Stream a plan (or what a run did) to an e.DO; return the number of steps sent.

    Args:
        source: a plan file, or a run directory (then ``plan_path`` is its plan).
        host: the robot's address (ignored with ``dry_run``).
        port: its rosbridge port.
        plan_path: the plan of a run directory.
        speed: the robot's speed override [%].
        segments: ``A..B`` (ids or 1-based indices), or all.
        resolution: joint waypoints per motion.
        record: where to write every frame sent and received (JSON lines).
        dry_run: connect to nothing (a simulated, always-acknowledging robot).
        confirm: called at each wait with its message; returns when the operator confirmed.
        before_moving: called with the number of steps once they are checked, before the first
            command (the CLI's confirmation prompt).
        heartbeat: arm the robot's watchdog while streaming.
        on_step: called after each step with (done, total, step).
        options: client timeouts and window.
        timeline: receives the (ack/publish, time) events of the stream (benchmarks).

    Raises:
        EdoError: the stream was refused or failed (a cancel was sent).
    """
    import time as _time

    from paci_cli.backends.edo import (
        DryRunTransport,
        EdoClient,
        EdoError,
        EdoOptions,
        Heartbeat,
        Recorder,
        RoslibpyTransport,
    )
    from paci_cli.send.stream import check, from_plan, from_run, select

    if source.is_dir():
        if plan_path is None:
            raise EdoError("a run directory needs its plan: give --plan")
        plan = read_plan(plan_path, str(plan_path))
        steps = from_run(source, plan, select(plan, segments), resolution)
    else:
        plan = read_plan(source, str(source))
        steps = from_plan(plan, select(plan, segments), resolution)
    if not 1 <= speed <= 100:
        raise EdoError(f"--speed {speed}: the override is a percentage, 1..100")
    check(steps, plan)
    if before_moving is not None:
        before_moving(len(steps))
    recorder = Recorder(record)
    transport = (
        DryRunTransport(recorder) if dry_run else RoslibpyTransport(host or "", port, recorder)
    )
    client = EdoClient(transport, options or EdoOptions())
    sent = 0
    sleep = (lambda _s: None) if dry_run else _time.sleep
    ask = confirm or (lambda _m: None)
    try:
        client.connect()
        beat = Heartbeat(transport) if heartbeat and not dry_run else None
        if beat is not None:
            beat.__enter__()
        try:
            for index, step in enumerate(steps):
                if step.kind == "move":
                    client.move(list(step.joints_deg), step.duration, step.fly, speed)
                elif step.kind == "gripper":
                    client.finish()
                    client.move([], step.duration, False, speed, gripper_mm=step.width_mm)
                elif step.kind == "wait":
                    client.finish()
                    ask(step.message)
                else:
                    client.finish()
                    sleep(step.duration)
                sent += 1
                if on_step is not None:
                    on_step(index + 1, len(steps), step)
            client.finish()
        finally:
            if beat is not None:
                beat.__exit__(None, None, None)
    except BaseException:
        client.cancel()
        raise
    finally:
        client.close()
        recorder.save()
        if timeline is not None:
            timeline.extend(client.timeline)
    return sent


def check_hov(
    plan_path: Path, segment: str, traces: list[Path], confirm_after: float = 2.0, seed: int = 0
) -> list[dict[str, Any]]:
    """Simulate every candidate of an occupancy segment against held-out traces.

    See :func:`paci_cli.run.occupancy_check.check_candidates`.
    """
    from paci_cli.human.trace import load_trace
    from paci_cli.run.occupancy_check import check_candidates

    plan = read_plan(plan_path, str(plan_path))
    robot = robot_for_plan(plan, str(plan_path))
    loaded = [load_trace(t, str(t)) for t in traces]
    return check_candidates(plan, robot, segment, loaded, confirm_after, seed, str(plan_path))
