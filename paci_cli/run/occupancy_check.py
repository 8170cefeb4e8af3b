"""``paci hov check``: every occupancy candidate simulated against held-out traces.

Each distinct feasible candidate's trajectory replaces the segment's in the plan, the whole plan
runs against every trace (traces not used to build the volumes), and the segment's simulated
execution — nominal time, time stopped, the rest (detours, stopping and restarting) — is set
against the candidate's prediction, with a seeded bootstrap 95 % interval of the simulated mean.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from paci_cli.backends.sim import SimBackend
from paci_cli.errors import Diagnostic, UserError
from paci_cli.human.sensor import EmulatedSensor, SensorOptions
from paci_cli.human.trace import HumanTrace
from paci_cli.kin.robot import RobotModel
from paci_cli.plan.model import CandidateRef, Plan
from paci_cli.run.loop import RunOptions, run_plan

RESAMPLES = 2000
"""Bootstrap resamples of the interval."""


def label(candidate: CandidateRef) -> str:
    """A candidate's name in tables: what it avoids."""
    return "ignore" if candidate.threshold is None else f"avoid p>={candidate.threshold:g}"


def interval(values: list[float], seed: int) -> tuple[float, float]:
    """Seeded percentile-bootstrap 95 % interval of the mean of ``values``."""
    from scipy.stats import bootstrap

    data = np.asarray(values, dtype=float)
    if len(data) < 2 or float(np.ptp(data)) == 0.0:
        mean = float(data.mean()) if len(data) else float("nan")
        return mean, mean
    result = bootstrap(
        (data,),
        np.mean,
        confidence_level=0.95,
        n_resamples=RESAMPLES,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    return float(result.confidence_interval.low), float(result.confidence_interval.high)


def check_candidates(
    plan: Plan,
    robot: RobotModel,
    segment: str,
    loaded: list[HumanTrace],
    confirm_after: float = 2.0,
    seed: int = 0,
    display: str = "plan",
    sensor_rate: float | None = None,
) -> list[dict[str, Any]]:
    """Run every candidate of an occupancy segment against traces; compare with the prediction.

    Args:
        plan: the compiled plan.
        robot: its robot model.
        segment: the id of the human_occupancy_volumes segment.
        loaded: held-out traces (not used to build the volumes).
        confirm_after: the emulated operator confirms waits after this long [s].
        seed: seed of the sensor noise and online planners (trace k: seed + k) and of the
            bootstrap.
        display: the plan's name in messages.
        sensor_rate: the emulated sensor's rate [Hz]; None: the sensor's default.

    Returns:
        One row per candidate: label, threshold, distinct, feasible, reason; predicted
        (nominal, stops, detours, total) and simulated (mean stops, detours, total, its 95 %
        interval, per-trace times); error (|predicted - simulated| / simulated), its interval;
        chosen; best (the fastest distinct candidate in simulation).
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
    sensor = SensorOptions() if sensor_rate is None else SensorOptions(rate=sensor_rate)
    rows: list[dict[str, Any]] = []
    for candidate in target.candidates:
        row: dict[str, Any] = {
            "label": label(candidate),
            "threshold": candidate.threshold,
            "feasible": candidate.feasible,
            "distinct": candidate.distinct,
            "reason": candidate.reason,
            "chosen": candidate.chosen,
            "best": False,
        }
        rows.append(row)
        if not candidate.feasible or not candidate.distinct or candidate.trajectory is None:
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
        times, stops, statuses = [], [], []
        for k, trace in enumerate(loaded):
            result = run_plan(
                swapped,
                robot,
                EmulatedSensor(
                    trace,
                    SensorOptions(sensor.rate, sensor.noise, sensor.latency, None, seed + k),
                ),
                trace.estops(),
                trace.confirms(),
                SimBackend(),
                RunOptions(seed=seed + k, confirm_after=confirm_after),
            )
            statuses.append(result.summary.status)
            for s in result.summary.segments:
                if s.id == segment:
                    times.append(s.duration)
                    stops.append(s.stopped_time)
        row.update(_compare(candidate, times, stops, seed))
        row["statuses"] = statuses
    distinct = [r for r in rows if "simulated" in r]
    if distinct:
        min(distinct, key=lambda r: float(r["simulated"]))["best"] = True
    return rows


def _compare(
    candidate: CandidateRef, times: list[float], stops: list[float], seed: int
) -> dict[str, Any]:
    """Predicted vs simulated numbers of one candidate."""
    nominal = candidate.duration
    simulated = float(np.mean(times)) if times else float("nan")
    low, high = interval(times, seed)
    stopped = float(np.mean(stops)) if stops else 0.0
    predicted = candidate.expected

    def error(value: float) -> float:
        return round(abs(predicted - value) / value, 4) if value > 0 else float("nan")

    return {
        "nominal": nominal,
        "predicted": predicted,
        "predicted_stops": candidate.stops,
        "predicted_detours": candidate.detours,
        "simulated": round(simulated, 4),
        "simulated_low": round(low, 4),
        "simulated_high": round(high, 4),
        "simulated_stops": round(stopped, 4),
        "simulated_detours": round(simulated - nominal - stopped, 4),
        "times": [round(t, 4) for t in times],
        "error": error(simulated),
        "error_range": [
            0.0 if low <= predicted <= high else min(error(low), error(high)),
            max(error(low), error(high)),
        ],
    }


def _segment_hint(name: str, ids: list[str]) -> str | None:
    """``did you mean …?`` for a segment id given on the command line."""
    from paci_cli.registry import did_you_mean

    close = did_you_mean(name, ids)
    return f"did you mean '{close}'?" if close else ("segments: " + ", ".join(ids) if ids else None)
