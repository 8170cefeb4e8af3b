"""The report page of a tuning study: Optuna's Pareto front, history and parameter importances.

One HTML page per study (``tune_NAME.html``) with three plotly figures that Optuna's own
visualisation module draws: the Pareto front of the first two objectives (constraints
honoured: infeasible trials greyed), the optimisation history of every objective, and the
parameters' importances per objective (PED-ANOVA, Optuna's default: the same study gives the
same page).
The page loads ``plotly.min.js`` from its folder, as the 3D replays do.
"""

from __future__ import annotations

import html
import math
import warnings
from pathlib import Path
from typing import Any

from paci_cli.io import atomic_write_text


def _feasibility(trial: Any) -> list[float]:
    values = trial.user_attrs.get("paci_constraints", [])
    return [math.inf if v is None else float(v) for v in values]


def _objective(k: int, sign: float = 1.0) -> Any:
    def value(trial: Any) -> float:
        return sign * float(trial.values[k])

    return value


def _first_two(trial: Any) -> tuple[float, float]:
    return float(trial.values[0]), float(trial.values[1])


def tune_html(study: Any, objectives: list[str], out: Path) -> Path:
    """Write ``out``, the page of ``study`` whose objectives are ``objectives``.

    Also writes ``plotly.min.js`` beside it unless it is there already.
    """
    import optuna
    import optuna.visualization as vis

    complete = [t for t in study.get_trials(deepcopy=False) if t.state.name == "COMPLETE"]
    sections: list[tuple[str, str, Any]] = []
    has_constraints = any(t.user_attrs.get("paci_constraints") for t in complete)
    if len(objectives) >= 2 and complete:
        figure = vis.plot_pareto_front(
            study,
            targets=_first_two,
            target_names=objectives[:2],
            constraints_func=_feasibility if has_constraints else None,
        )
        sections.append(
            (
                "Pareto front",
                f"Every complete trial by {objectives[0]} and {objectives[1]}; the front (no "
                "trial better in both) highlighted"
                + ("; trials breaking a constraint greyed." if has_constraints else "."),
                figure,
            )
        )
    for k, name in enumerate(objectives):
        if not complete:
            break
        maximized = study.directions[k] == optuna.study.StudyDirection.MAXIMIZE
        figure = vis.plot_optimization_history(
            study,
            target=_objective(k, -1.0 if maximized else 1.0),
            target_name=f"-{name}" if maximized else name,
        )
        sections.append(
            (
                f"History: {name}",
                f"{name} of each trial by trial number, with the best so far (an objective to "
                "maximise is drawn negated: lower is better in every history).",
                figure,
            )
        )
    params = {p for t in complete for p in t.params}
    if len(complete) >= 2 and len(params) >= 2:
        for k, name in enumerate(objectives):
            maximized = study.directions[k] == optuna.study.StudyDirection.MAXIMIZE
            with warnings.catch_warnings():  # "low values are important": so they are here
                warnings.simplefilter("ignore", UserWarning)
                figure = vis.plot_param_importances(
                    study,
                    evaluator=optuna.importance.PedAnovaImportanceEvaluator(),
                    target=_objective(k, -1.0 if maximized else 1.0),
                    target_name=f"-{name}" if maximized else name,
                )
            sections.append(
                (
                    f"Importances: {name}",
                    f"How much each parameter decides {name} (PED-ANOVA over the complete "
                    "trials: how differently it is distributed among the best 10 % of trials "
                    "than among all; fractions summing to 1).",
                    figure,
                )
            )
    out.parent.mkdir(parents=True, exist_ok=True)
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'>",
        f"<title>paci tune: {html.escape(study.study_name)}</title>",
        "<script src='plotly.min.js'></script></head><body style='font-family:sans-serif'>",
        f"<h1>Study {html.escape(study.study_name)}</h1>",
        f"<p>{len(complete)} complete trials; objectives: {html.escape(', '.join(objectives))}."
        "</p>",
    ]
    if not sections:
        parts.append("<p>No complete trial yet: nothing to plot.</p>")
    for k, (title, text, figure) in enumerate(sections):
        parts.append(f"<h2>{html.escape(title)}</h2><p>{html.escape(text)}</p>")
        parts.append(figure.to_html(include_plotlyjs=False, full_html=False, div_id=f"fig{k}"))
    parts.append("</body></html>")
    js = out.parent / "plotly.min.js"
    if not js.exists():
        from plotly.offline import get_plotlyjs

        atomic_write_text(js, get_plotlyjs())
    atomic_write_text(out, "\n".join(parts) + "\n")
    return out
