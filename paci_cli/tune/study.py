"""A tuning study: Optuna asks for parameter sets, the sweep's executions judge them.

Each trial is a set of executions (every trace × repeat) through the sweep's execution code
(:func:`paci_cli.sweep.execution.execute`, the same rows as ``paci sweep``), on the sweep's
executors. Execution ``k`` of every trial has the same seed (common random numbers: trials
differ by their parameters only). Trials are asked in batches of ``batch`` and their
executions run together on the executor; a trial is told as soon as its last execution is
in, so an interrupted study keeps every finished trial. Before each ask the sampler is
re-created with a seed derived from the study's seed and the trial's number, so that the
parameters depend only on what the storage holds: the same command gives the same trials,
whether it ran in one go or was killed and run again, on a pool or on Dask.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from paci_cli.human.prediction.separation import PredictionOverride
from paci_cli.human.sensor import SensorOptions
from paci_cli.human.synth import Obstruction
from paci_cli.sweep.execution import Job, Scenario, job_seed
from paci_cli.sweep.executors import Executor, InProcess
from paci_cli.sweep.separation import SeparationParameters
from paci_cli.tune import storage as stored
from paci_cli.tune.objectives import (
    METRICS,
    Constraint,
    failure_of,
    metrics_of,
    option_error,
    parse_constraints,
    parse_objectives,
)
from paci_cli.tune.space import Space

if TYPE_CHECKING:
    import optuna

SAMPLERS = ("tpe", "nsga2", "random")
MAX_EXECUTIONS = 200_000
"""Most executions (trials × traces × repeats) one command may run."""

TrialCallback = Callable[[int, str, int, int], None]
"""Called with (trial number, state, trials finished, trials wanted)."""


@dataclass(frozen=True)
class TuneOptions:
    """What a tuning study searches, how it judges a trial, and where it is stored.

    Attributes:
        segments: ids of the (consecutive) segments each execution runs.
        space: the ``--space`` values.
        objectives: the ``--objective`` metric names (see :mod:`paci_cli.tune.objectives`).
        constraints: the ``--constraint`` values.
        trials: trials the study should hold when the command ends (finished ones count).
        repeats: executions per trace and trial.
        batch: trials asked together and executed concurrently.
        seed: the study's seed (sampler and executions).
        sampler: ``tpe`` (multi-objective TPE), ``nsga2`` or ``random``.
        startup: random trials before TPE models the results.
        population: NSGA-II's population size.
        storage: a SQLAlchemy URL or a SQLite file.
        name: the study's name in the storage.
        humans: trace files (times from the first tuned segment's start), or
        obstruction: the synthetic forearm; neither: nobody.
        sensor, rate, confirm_after, separation, planning_budget, planning_latency,
            prediction: as for ``paci sweep`` (:class:`paci_cli.sweep.study.SweepOptions`;
            a searched ``horizon`` replaces the prediction's).
        reclaim: re-run every RUNNING trial, including those of other hosts (only when no
            other machine is working on the study).
    """

    segments: tuple[str, ...]
    space: tuple[str, ...]
    objectives: tuple[str, ...] = ("time", "min_separation")
    constraints: tuple[str, ...] = ()
    trials: int = 50
    repeats: int = 20
    batch: int = 4
    seed: int = 0
    sampler: str = "tpe"
    startup: int = 10
    population: int = 20
    storage: str = stored.DEFAULT_STORAGE
    name: str = "tune"
    humans: tuple[Path, ...] = ()
    obstruction: Obstruction | None = None
    sensor: SensorOptions = field(default_factory=SensorOptions)
    rate: float = 100.0
    confirm_after: float = 2.0
    separation: SeparationParameters = field(default_factory=SeparationParameters)
    planning_budget: int | None = None
    planning_latency: float | None = None
    prediction: PredictionOverride | None = None
    reclaim: bool = False


@dataclass
class TuneResult:
    """What a command did to the study: trials run now, re-run orphans, the study's totals."""

    study: optuna.Study
    ran: int
    reclaimed: list[int]
    finished: int
    s_p: float


def derived_seed(seed: int, number: int) -> int:
    """The sampler's seed before asking trial ``number`` of a study seeded ``seed``."""
    digest = hashlib.sha256(f"tune:{seed}:{number}".encode()).digest()
    return int.from_bytes(digest[:4], "little")


def make_sampler(options: TuneOptions, seed: int) -> Any:
    """The Optuna sampler of ``options``, seeded ``seed`` (constraints: each trial's own)."""
    import optuna

    if options.sampler == "nsga2":
        return optuna.samplers.NSGAIISampler(population_size=options.population, seed=seed)
    if options.sampler == "random":
        return optuna.samplers.RandomSampler(seed=seed)
    return optuna.samplers.TPESampler(
        n_startup_trials=options.startup,
        multivariate=True,
        constant_liar=False,
        seed=seed,
    )


def _check(options: TuneOptions) -> None:
    if options.sampler not in SAMPLERS:
        raise option_error(
            "--sampler", f"--sampler {options.sampler!r}: one of {', '.join(SAMPLERS)}"
        )
    for flag, value in (("--trials", options.trials), ("--repeats", options.repeats)):
        if value < 1:
            raise option_error(flag, f"{flag} must be >= 1")
    if options.batch < 1:
        raise option_error("--batch", "--batch must be >= 1")
    if options.humans and options.obstruction is not None:
        raise option_error("--human", "give --human or --obstruct, not both")
    runs = options.trials * max(1, len(options.humans)) * options.repeats
    if runs > MAX_EXECUTIONS:
        raise option_error(
            "--trials", f"{runs} executions; a study command runs at most {MAX_EXECUTIONS}"
        )


def run_tune(
    plan_path: Path,
    options: TuneOptions,
    executor: Executor | None = None,
    on_trial: TrialCallback | None = None,
) -> TuneResult:
    """Run (or continue) a study until it holds ``options.trials`` finished trials.

    Raises:
        UserError: a bad plan, segment, space, objective, constraint, human or study; or a
            study of the same name made with other settings. Nothing runs then.
    """
    import optuna
    from optuna.trial import TrialState

    from paci_cli.plan.io import read_plan
    from paci_cli.plan.robot import robot_for_plan
    from paci_cli.sweep.execution import prepare, subplan
    from paci_cli.sweep.grid import distances_of
    from paci_cli.sweep.separation import protective_distance, robot_motion

    _check(options)
    objectives = parse_objectives(options.objectives)
    constraints = parse_constraints(options.constraints)
    plan = read_plan(plan_path, str(plan_path))
    robot = robot_for_plan(plan, str(plan_path))
    part = subplan(plan, tuple(options.segments))
    controllers = {c for s in part.segments for c in s.behavior.controllers}
    space = Space.parse(list(options.space), controllers)
    bases = [s.behavior.distances for s in part.segments]
    space.check(bases)
    speed, stop_time = robot_motion(part, robot)
    sp = protective_distance(options.separation, speed, stop_time, options.sensor, options.rate)
    _check_reachable(constraints, space, bases[0], sp.total)
    traces: list[str | None] = [str(h.resolve()) for h in options.humans] or [None]
    scenarios = [
        Scenario(
            plan=str(plan_path.resolve()),
            segments=tuple(options.segments),
            trace=trace,
            obstruction=options.obstruction,
            sensor=options.sensor,
            rate=options.rate,
            confirm_after=options.confirm_after,
            planning_budget=options.planning_budget,
            planning_latency=options.planning_latency,
            prediction=options.prediction,
        )
        for trace in traces
    ]
    for scenario in scenarios:
        prepare(scenario)  # a bad trace or obstruction is refused here, not in a worker
    config = _config(options, plan, space, objectives, constraints)
    distributions = space.distributions()
    directions: list[Any] = [METRICS[o][0] for o in objectives]
    needs_time = any(o.startswith("time") for o in objectives)
    per_trial = len(scenarios) * options.repeats

    with stored.quiet():
        study = _open(options, config, directions)
        me = stored.owner()
        orphans = [
            t
            for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,))
            if options.reclaim or stored.is_orphan(t.user_attrs.get(stored.OWNER_KEY))
        ]
        ran = 0
        seeds = [job_seed(options.seed, 0, k) for k in range(per_trial)]

        def jobs_of(trial: Pending) -> list[Job]:
            return [
                Job(scenarios[k // options.repeats], trial.number, trial.params, k, seeds[k])
                for k in range(per_trial)
            ]

        def finish(trial: Pending, rows: list[dict[str, Any]]) -> str:
            margin = distances_of(trial.params, bases[0]).reaction - sp.total
            metrics = metrics_of(rows, margin)
            live = optuna.trial.Trial(study, trial.trial_id)
            live.set_user_attr("paci_metrics", _plain(metrics))
            live.set_user_attr("paci_rows", [_plain(r) for r in sorted(rows, key=_repeat)])
            live.set_user_attr("paci_constraints", [c.value(metrics) for c in constraints])
            for c in constraints:
                live.set_constraint(c.text, c.value(metrics))
            reason = failure_of(rows, needs_time)
            if reason is not None:
                live.set_user_attr("paci_fail_reason", reason)
                study.tell(trial.number, state=TrialState.FAIL)
                return "failed"
            study.tell(trial.number, [metrics[o] for o in objectives])
            return "complete"

        batch = [_pending(t) for t in orphans]
        for trial in batch:
            optuna.trial.Trial(study, trial.trial_id).set_user_attr(stored.OWNER_KEY, me)
        reclaimed = [t.number for t in batch]
        while True:
            if not batch:
                everything = study.get_trials(deepcopy=False)
                finished = sum(t.state.is_finished() for t in everything)
                running = sum(t.state == TrialState.RUNNING for t in everything)
                need = min(
                    options.batch - finished % options.batch, options.trials - finished - running
                )
                if need <= 0:
                    break
                for _ in range(need):
                    number = len(study.get_trials(deepcopy=False))
                    study.sampler = make_sampler(options, derived_seed(options.seed, number))
                    asked = study.ask(distributions)
                    asked.set_user_attr(stored.OWNER_KEY, me)
                    batch.append(Pending(asked.number, asked._trial_id, _floats(asked.params)))
            pending: dict[int, tuple[Pending, list[dict[str, Any]]]] = {
                t.number: (t, []) for t in batch
            }
            done = [sum(t.state.is_finished() for t in study.get_trials(deepcopy=False))]

            def row_done(
                row: dict[str, Any],
                pending: dict[int, tuple[Pending, list[dict[str, Any]]]] = pending,
                done: list[int] = done,
            ) -> None:
                trial, rows = pending[int(row["point"])]
                rows.append(row)
                if len(rows) == per_trial:
                    state = finish(trial, rows)
                    done[0] += 1
                    if on_trial is not None:
                        on_trial(trial.number, state, done[0], options.trials)

            (executor or InProcess()).run([job for t in batch for job in jobs_of(t)], row_done)
            ran += len(batch)
            batch = []
        finished = sum(t.state.is_finished() for t in study.get_trials(deepcopy=False))
    return TuneResult(study, ran, reclaimed, finished, sp.total)


@dataclass(frozen=True)
class Pending:
    """A trial being run: its number, storage id and parameters."""

    number: int
    trial_id: int
    params: dict[str, float]


def _floats(params: dict[str, Any]) -> dict[str, float]:
    return {k: float(v) for k, v in params.items()}


def _pending(trial: optuna.trial.FrozenTrial) -> Pending:
    return Pending(trial.number, trial._trial_id, _floats(trial.params))


def _repeat(row: dict[str, Any]) -> int:
    return int(row["repeat"])


def _plain(value: Any) -> Any:
    """JSON-safe copies: NaN and infinities become None."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _check_reachable(constraints: list[Constraint], space: Space, base: Any, sp: float) -> None:
    """Refuse ``t>=S_p`` (or ``margin>=X``) when no t of the space reaches it."""
    for c in constraints:
        if c.metric != "margin":
            continue
        low, high = space.reaction_range(base)
        margins = (low - sp, high - sp)
        if (c.op == ">=" and max(margins) < c.bound) or (c.op == "<=" and min(margins) > c.bound):
            raise option_error(
                "--constraint",
                f"--constraint {c.text!r}: contradicts the space: t spans {low:.3f}..{high:.3f} m "
                f"and S_p = {sp:.3f} m, so t - S_p spans {margins[0]:.3f}..{margins[1]:.3f} m",
                c.position,
                1,
                "widen the space's reaction distance (d, R or t) or relax the constraint",
            )


def _config(
    options: TuneOptions,
    plan: Any,
    space: Space,
    objectives: list[str],
    constraints: list[Constraint],
) -> dict[str, Any]:
    """What makes two commands the same study (everything but --trials and the executor)."""
    return {
        "task": plan.task.name,
        "plan_sha256": plan.content_sha256,
        "segments": list(options.segments),
        "space": [p.text for p in space.parameters],
        "objectives": objectives,
        "constraints": [c.text for c in constraints],
        "repeats": options.repeats,
        "batch": options.batch,
        "seed": options.seed,
        "sampler": options.sampler,
        "startup": options.startup,
        "population": options.population,
        "humans": [_digest(h) for h in options.humans],
        "obstruction": asdict(options.obstruction) if options.obstruction else None,
        "sensor": asdict(options.sensor),
        "rate": options.rate,
        "confirm_after": options.confirm_after,
        "separation": asdict(options.separation),
        "planning_budget": options.planning_budget,
        "planning_latency": options.planning_latency,
        "prediction": asdict(options.prediction) if options.prediction else None,
    }


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _open(options: TuneOptions, config: dict[str, Any], directions: list[Any]) -> optuna.Study:
    import optuna

    storage = stored.open_storage(options.storage)
    names = [s.study_name for s in optuna.get_all_study_summaries(storage)]
    if options.name not in names:
        study = optuna.create_study(storage=storage, study_name=options.name, directions=directions)
        study.set_user_attr(stored.CONFIG_KEY, config)
        return study
    study = optuna.load_study(study_name=options.name, storage=storage)
    before = study.user_attrs.get(stored.CONFIG_KEY)
    config = json.loads(json.dumps(config))
    if before != config:
        changed = sorted(
            k for k in set(config) | set(before or {}) if (before or {}).get(k) != config.get(k)
        )
        raise stored.study_error(
            f"--study {options.storage}: study {options.name!r} was made with other settings "
            f"({', '.join(changed)} differ)",
            "give the same settings to continue it (only --trials may grow), or a new --study-name",
        )
    return study
