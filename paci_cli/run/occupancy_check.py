"""``paci hov check``: every occupancy candidate simulated against held-out traces.

Each feasible candidate's trajectory replaces the segment's in the plan, the whole plan runs
against every trace (traces not used to build the volumes), and the segment's mean simulated
duration is set against the candidate's expected time T + π D.
"""

from __future__ import annotations

from typing import Any

from paci_cli.backends.sim import SimBackend
from paci_cli.errors import Diagnostic, UserError
from paci_cli.human.sensor import EmulatedSensor, SensorOptions
from paci_cli.human.trace import HumanTrace
from paci_cli.kin.robot import RobotModel
from paci_cli.plan.model import Plan
from paci_cli.run.loop import RunOptions, run_plan


def check_candidates(
    plan: Plan,
    robot: RobotModel,
    segment: str,
    loaded: list[HumanTrace],
    confirm_after: float = 2.0,
    seed: int = 0,
    display: str = "plan",
) -> list[dict[str, Any]]:
    """Run every candidate of an occupancy segment against traces; compare with the prediction.

    Each feasible candidate's trajectory replaces the segment's in the plan, the whole plan
    runs against every trace (traces not used to build the volumes), and the segment's mean
    simulated duration is set against the candidate's expected time T + π D.

    Returns:
        One row per candidate: threshold, predicted, simulated mean, error, chosen, best.
    """
    target = next((s for s in plan.segments if s.id == segment), None)
    if target is None or not target.candidates:
        raise UserError(
            f"no occupancy segment {segment!r}",
            [
                Diagnostic(
                    display,
                    0,
                    0,
                    "run-option",
                    f"the plan has no human_occupancy_volumes segment {segment!r}",
                    _segment_hint(segment, [s.id for s in plan.segments if s.candidates]),
                )
            ],
        )
    rows = []
    for candidate in target.candidates:
        if not candidate.feasible or candidate.trajectory is None:
            continue
        swapped = plan.model_copy(
            update={
                "segments": [
                    s.model_copy(
                        update={
                            "trajectory": candidate.trajectory,
                            "nominal_duration": candidate.duration,
                        }
                    )
                    if s.id == segment
                    else s
                    for s in plan.segments
                ]
            }
        )
        durations = []
        for k, trace in enumerate(loaded):
            result = run_plan(
                swapped,
                robot,
                EmulatedSensor(trace, SensorOptions(seed=seed + k)),
                trace.estops(),
                trace.confirms(),
                SimBackend(),
                RunOptions(seed=seed + k, confirm_after=confirm_after),
            )
            durations += [s.duration for s in result.summary.segments if s.id == segment]
        simulated = sum(durations) / len(durations) if durations else float("nan")
        rows.append(
            {
                "threshold": candidate.threshold,
                "predicted": candidate.expected,
                "nominal": candidate.duration,
                "simulated": round(simulated, 4),
                "error": round(abs(candidate.expected - simulated) / simulated, 4)
                if durations
                else None,
                "chosen": candidate.chosen,
            }
        )
    best = min(rows, key=lambda r: float(r["simulated"] or 0.0)) if rows else None
    for row in rows:
        row["best"] = row is best
    return rows


def _segment_hint(name: str, ids: list[str]) -> str | None:
    """``did you mean …?`` for a segment id given on the command line."""
    from paci_cli.registry import did_you_mean

    close = did_you_mean(name, ids)
    return f"did you mean '{close}'?" if close else ("segments: " + ", ".join(ids) if ids else None)
