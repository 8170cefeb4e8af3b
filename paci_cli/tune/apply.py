"""``paci tune apply``: a derived task (``extends``) holding one trial's parameters.

The derived file extends the tuned task and names only the tuned segments, each with its
whole behaviour block (``extends`` replaces a segment's ``behavior`` as a whole): the block
as the task wrote it, with the trial's reaction distance t, inflation radius R (and any
emergency or alert distance, prediction horizon and cost coefficient the study searched, and
the ``--predict``/``--horizon`` the study ran with). It is checked like
``paci validate`` (schema and semantic checks) before it replaces anything.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from paci_cli.errors import Diagnostic, UserError
from paci_cli.formats.distances import SafetyDistances
from paci_cli.sweep.grid import cost_overrides, distances_of
from paci_cli.tune.storage import CONFIG_KEY, study_error

if TYPE_CHECKING:
    import optuna


def _apply_error(option: str, message: str, hint: str | None = None) -> UserError:
    return UserError(message, [Diagnostic(option, 0, 0, "tune-study", message, hint)])


def chosen_trial(study: optuna.Study, number: int) -> optuna.trial.FrozenTrial:
    """Trial ``number`` of the study, which must be complete.

    Raises:
        UserError: no such trial, or one that failed or is still running.
    """
    trials = {t.number: t for t in study.get_trials(deepcopy=False)}
    if number not in trials:
        raise _apply_error(
            "--trial",
            f"--trial {number}: study {study.study_name!r} has no trial {number}",
            f"its trials are 0..{len(trials) - 1}" if trials else "it has no trial yet",
        )
    trial = trials[number]
    if trial.state.name != "COMPLETE":
        reason = trial.user_attrs.get("paci_fail_reason", "")
        raise _apply_error(
            "--trial",
            f"--trial {number}: the trial is {trial.state.name.lower()}"
            + (f" ({reason})" if reason else ""),
            "pick a complete trial: `paci tune show` lists the Pareto front",
        )
    return trial


def derived_task(
    study: optuna.Study, number: int, task_path: Path, out: Path, name: str | None = None
) -> Path:
    """Write ``out``: a task extending ``task_path`` with trial ``number``'s parameters.

    Raises:
        UserError: a trial that cannot be applied, a task the study did not tune, or a
            derived task that does not validate (nothing is written then).
    """
    from paci_cli.errors import TaskFileError
    from paci_cli.io import atomic_write_text
    from paci_cli.spec.load import load_task
    from paci_cli.spec.validation import check_task

    trial = chosen_trial(study, number)
    config = study.user_attrs.get(CONFIG_KEY)
    if not isinstance(config, dict):
        raise study_error(f"study {study.study_name!r} was not made by paci tune")
    loaded = load_task(task_path)
    task = loaded.task
    if config.get("task") not in (None, task.name):
        raise _apply_error(
            str(task_path),
            f"{task_path}: the study tuned task {config['task']!r}, this file is {task.name!r}",
        )
    if out.resolve() == task_path.resolve():
        raise _apply_error("--as", f"--as {out}: give a new file, not the tuned task itself")
    params = {k: float(v) for k, v in trial.params.items()}
    costs = cost_overrides(params)
    defaults = SafetyDistances.of(task.defaults)
    by_id = {s.id: s for s in task.segments}
    segments = []
    for sid in config.get("segments", []):
        if sid not in by_id:
            raise _apply_error(
                str(task_path), f"{task_path}: no segment {sid!r} (tuned by the study)"
            )
        behavior = by_id[sid].behavior
        base = behavior.distances(defaults)
        d = distances_of(params, base)
        block: dict[str, Any] = behavior.model_dump(mode="json", exclude_unset=True)
        block["kind"] = behavior.kind
        block["reaction_distance"] = d.reaction
        block["inflation_radius"] = d.inflation
        if d.emergency != base.emergency:
            block["emergency_distance"] = d.emergency
        if d.alert != base.alert:
            block["alert_distance"] = d.alert
        prediction = config.get("prediction") or {}
        if prediction.get("predictor") is not None:
            block["predictor"] = prediction["predictor"]
        if "horizon" in params:
            block["horizon"] = params["horizon"]
        elif prediction.get("horizon") is not None:
            block["horizon"] = prediction["horizon"]
        for controller, terms in costs.items():
            if controller in behavior.controllers:
                table = dict(block.get("costs", {}).get(controller, {}))
                table.update(terms)
                block.setdefault("costs", {})[controller] = table
        segments.append({"id": sid, "behavior": block})
    parent = os.path.relpath(task_path.resolve(), out.resolve().parent)
    data = {
        "version": 1,
        "name": name or f"{task.name}-trial-{number}",
        "extends": parent,
        "segments": segments,
    }
    values = ", ".join(
        f"{o} {v:.4g}"
        for o, v in zip(config.get("objectives", []), trial.values or [], strict=False)
    )
    header = (
        f"# {data['name']}: trial {number} of study {study.study_name!r} (paci tune apply)\n"
        f"# {values}\n"
    )
    text = header + yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
    staged = out.with_name(f".{out.name}.staged")
    staged.write_text(text, encoding="utf-8")
    try:
        checked = load_task(staged, str(out))
        problems, _ = check_task(checked, kinematics=False)
        errors = [p for p in problems if p.severity == "error"]
        if errors:
            raise TaskFileError(f"{out}: the derived task does not validate", errors)
    finally:
        staged.unlink(missing_ok=True)
    atomic_write_text(out, text)
    return out
