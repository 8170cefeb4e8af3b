"""The library surface of paci: what the CLI (and users' scripts) call.

Functions here never print and never exit; they return results or raise :class:`PaciError`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from paci_cli.errors import Diagnostic, TaskFileError, sort_diagnostics
from paci_cli.spec.load import LoadedTask, load_task

if TYPE_CHECKING:
    from paci_cli.human.sensor import SensorOptions
    from paci_cli.human.sources.summary import SourceSummary
    from paci_cli.human.synth import Obstruction
    from paci_cli.kin.robot import RobotModel
    from paci_cli.kinds import KindInfo
    from paci_cli.plan.model import Plan
    from paci_cli.results.directory import RunDirectory
    from paci_cli.results.summary import RunSummary
    from paci_cli.run.loop import RunOptions, RunResult
    from paci_cli.run.segment import SegmentRun
    from paci_cli.spec.validation import Resolution
    from paci_cli.sweep.executors import Executor
    from paci_cli.sweep.study import SweepOptions, SweepResult
    from paci_cli.tune.analysis import Findings
    from paci_cli.tune.study import TuneOptions, TuneResult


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
    resolution: Resolution | None = None
    """The robot and the configurations the kinematic checks chose (for ``--table``)."""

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
    report.diagnostics, report.resolution = check_task(loaded, kinematics)
    return report


def task_schema() -> dict[str, Any]:
    """The JSON Schema of the task file (see :mod:`paci_cli.schemas`)."""
    from paci_cli.schemas import task_schema as _task_schema

    return _task_schema()


def file_schemas() -> dict[str, dict[str, Any]]:
    """The JSON Schema of every file paci reads or writes, by file name."""
    from paci_cli.schemas import file_schemas as _file_schemas

    return _file_schemas()


def write_schemas(folder: Path) -> list[Path]:
    """Write the JSON Schemas of paci's files (task, volumes, plan, run summary) into ``folder``."""
    from paci_cli.schemas import write_schemas as _write

    return _write(folder)


def list_kinds() -> list[KindInfo]:
    """Every registered technique, behaviour, controller, robot model and robot backend."""
    from paci_cli.kinds import list_kinds as _list

    return _list()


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
        return write_plan(plan, out)  # sealed by the one serialisation it writes
    return seal(plan)


def read_plan(path: Path, display: str | None = None) -> Plan:
    """Read and check a plan file (format, version, schema, integrity)."""
    from paci_cli.plan.io import read_plan as _read

    return _read(path, display)


def robot_for_plan(plan: Plan, display: str) -> RobotModel:
    """Load the robot a plan was compiled for; refuse it if the model changed since."""
    from paci_cli.plan.robot import robot_for_plan as _robot

    return _robot(plan, display)


def run_plan_files(
    plan_path: Path,
    trace_path: str | Path | None,
    out: Path | None,
    options: RunOptions | None = None,
    sensor_options: SensorOptions | None = None,
    on_cycle: Callable[[float, SegmentRun, float], None] | None = None,
    backend: str = "sim",
    backend_options: dict[str, str] | None = None,
    human_map: Path | None = None,
) -> RunResult:
    """Run a plan file against a human source; write the run directory ``out`` when given.

    Without a source (``trace_path`` ``None``) the cell is empty: no person is sensed.

    Args:
        plan_path: the plan file.
        trace_path: the ``--human`` source (a trace file, a bag, ``rosbridge://…``;
            docs/sensing.md), or ``None`` for an empty cell.
        out: the run directory to write, or ``None``.
        options: the loop's tunables (:class:`paci_cli.run.loop.RunOptions`).
        sensor_options: the emulated sensor's settings.
        on_cycle: called after every cycle (live views).
        backend: the robot backend's kind (``paci kinds`` lists them).
        backend_options: its options (``--host``, ``--port``, ``--backend-option``).
        human_map: the sensing map of a tracker source (``--map``), or ``None``.

    Returns:
        The :class:`paci_cli.run.loop.RunResult`.

    Raises:
        PlanFileError, TraceFileError: bad inputs (nothing is run).
        BackendError: no such backend, bad options, or the robot refused to start (nothing
            is written).
    """
    from paci_cli.backends import connect_backend
    from paci_cli.human.sensor import SensorOptions
    from paci_cli.human.sources.inputs import human_input
    from paci_cli.run.loop import run_plan
    from paci_cli.run.recorder import RunRecorder

    plan = read_plan(plan_path, str(plan_path))
    robot = robot_for_plan(plan, str(plan_path))
    human = human_input(trace_path, human_map, sensor_options or SensorOptions())
    try:
        robot_backend = connect_backend(backend, backend_options or {}, plan, out)
    except BaseException:
        human.close()
        raise
    try:
        recorder = RunRecorder(out, robot.joint_names) if out is not None else None
    except BaseException:
        robot_backend.close()
        human.close()
        raise
    try:
        result = run_plan(
            plan,
            robot,
            human.sensor,
            human.estops,
            human.confirms,
            robot_backend,
            options,
            recorder,
            on_cycle,
        )
        if out is not None:
            human.record(out)  # a live source: what was received (docs/sensing.md)
        return result
    finally:
        human.close()
        if recorder is not None:
            recorder.discard()  # a run that failed leaves no staging folder behind


def read_run_summary(folder: Path) -> RunSummary:
    """The summary of a run directory, checked (see :mod:`paci_cli.results.directory`)."""
    from paci_cli.results.directory import read_summary

    if not folder.is_dir():
        from paci_cli.errors import UserError

        raise UserError(
            f"not a run directory: {folder}",
            [Diagnostic(str(folder), 0, 0, "run-dir", f"no such folder: {folder}")],
        )
    return read_summary(folder)


def read_run(folder: Path) -> RunDirectory:
    """A run directory read back and checked: summary, events, telemetry."""
    from paci_cli.results.directory import read_run_directory

    return read_run_directory(folder)


def synthesize_trace(
    plan_path: Path, out: Path, obstruction: Obstruction | None = None, **settings: Any
) -> int:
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
    runs: list[Path],
    out: Path,
    segment: str | None = None,
    plan_path: Path | None = None,
    pages: list[Path] | None = None,
) -> list[Path]:
    """Plots of runs (Fig. 8, Fig. 9, separation), 3D replays (with the plan) and index.html.

    ``pages``: other pages of ``out`` the index links to (see :func:`tune_report`).

    Returns:
        The files written.
    """
    from paci_cli.report.build import build_report

    plan = robot = None
    if plan_path is not None:
        plan = read_plan(plan_path, str(plan_path))
        robot = robot_for_plan(plan, str(plan_path))
    return build_report(runs, out, segment, plan, robot, pages)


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
        speed: the plan's timing [%] (each move's override follows its planned time).
        segments: ``A..B`` (ids or 1-based indices), or all.
        resolution: joint waypoints per motion at least (more keep them 0.25 s apart and
            the chords within 5 mm of the path).
        record: where to write every frame sent and received (JSON lines).
        dry_run: connect to nothing (a scripted, always-acknowledging robot).
        confirm: called at each wait with its message; returns when the operator confirmed.
        before_moving: called with the number of steps once they are checked, before the first
            command (the CLI's confirmation prompt).
        heartbeat: arm the robot's watchdog while streaming.
        on_step: called after each step with (done, total, step).
        options: client timeouts and window (:class:`paci_cli.edo.client.EdoOptions`).
        timeline: receives the (ack/publish, time) events of the stream (benchmarks).

    Raises:
        EdoError: the stream was refused or failed (a cancel was sent).
    """
    from paci_cli.edo.client import EdoOptions
    from paci_cli.edo.protocol import EdoError
    from paci_cli.edo.steps import steps_to_send
    from paci_cli.edo.stream import SendOptions, stream

    settings = SendOptions(host, port, speed, record, dry_run, heartbeat, options or EdoOptions())
    if source.is_dir():
        if plan_path is None:
            raise EdoError("a run directory needs its plan: give --plan")
        plan = read_plan(plan_path, str(plan_path))
        display = str(plan_path)
    else:
        plan = read_plan(source, str(source))
        display = str(source)
    robot = robot_for_plan(plan, display)
    steps = steps_to_send(source, plan, robot, segments, resolution)
    if before_moving is not None:
        before_moving(len(steps))
    speed_of_fingers = plan.robot.gripper.speed if plan.robot.gripper is not None else 0.04
    return stream(
        steps,
        plan.robot.limits.velocity,
        settings,
        confirm,
        on_step,
        timeline,
        gripper_speed=speed_of_fingers,
    )


def init_edo(
    host: str | None,
    port: int = 9090,
    record: Path | None = None,
    dry_run: bool = False,
    before_calibrating: Callable[[str], None] | None = None,
    on_step: Callable[[str], None] | None = None,
    options: Any = None,
) -> list[str]:
    """Bring an e.DO to CALIBRATED (init, brake release, calibration); return the steps taken.

    Raises:
        EdoError: a step failed (its message says which and why).
    """
    from paci_cli.edo.client import EdoOptions
    from paci_cli.edo.stream import SendOptions, run_init

    settings = SendOptions(host, port, 100, record, dry_run, False, options or EdoOptions())
    return run_init(settings, before_calibrating, on_step)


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


def import_trace(source: str, map_path: Path | None, out: Path) -> SourceSummary:
    """Convert a recording (a bag, through its sensing map) into a CSV trace; summarise it.

    See :mod:`paci_cli.human.sources` and docs/sensing.md.
    """
    from paci_cli.human.sources.files import import_source

    return import_source(source, map_path, out)


def show_trace(source: str, map_path: Path | None = None) -> SourceSummary:
    """Summarise a human source (a trace, a bag, a live topic): people, parts, rate, gaps."""
    from paci_cli.human.sources.files import read_source

    return read_source(source, map_path)


def run_tune(
    plan_path: Path,
    options: TuneOptions,
    executor: Executor | None = None,
    on_trial: Callable[[int, str, int, int], None] | None = None,
) -> TuneResult:
    """Run or continue a tuning study (see :func:`paci_cli.tune.study.run_tune`)."""
    from paci_cli.tune.study import run_tune as _run_tune

    return _run_tune(plan_path, options, executor, on_trial)


def tune_findings(storage: str, name: str = "tune") -> Findings:
    """A tuning study's trials, Pareto front and best trade-offs."""
    from paci_cli.tune.analysis import findings
    from paci_cli.tune.storage import load_study

    return findings(load_study(storage, name))


def apply_tune_trial(
    storage: str, name: str, trial: int, task: Path, out: Path, task_name: str | None = None
) -> Path:
    """Write a task extending ``task`` with trial ``trial``'s parameters (validated)."""
    from paci_cli.tune.apply import derived_task
    from paci_cli.tune.storage import load_study

    return derived_task(load_study(storage, name), trial, task, out, task_name)


def tune_report(storage: str, name: str, out: Path) -> Path:
    """Write a study's report page (Pareto front, history, importances) into folder ``out``."""
    from paci_cli.report.tune import tune_html
    from paci_cli.tune.analysis import findings
    from paci_cli.tune.storage import load_study, quiet

    study = load_study(storage, name)
    with quiet():
        return tune_html(study, findings(study).objectives, out / f"tune_{name}.html")
