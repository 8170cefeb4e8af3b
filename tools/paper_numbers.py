"""Every number of the paper's case study, measured with paci (make paper → docs/paper.md).

Compiles customization A, runs the three interaction cases of examples/traces (and the
variants the paper reasons about: case 2 replanning at once, case 3 waiting), and prints the
figures docs/paper.md sets beside the paper's, as JSON. Deterministic: the same numbers on any
machine (the compile time excepted, which is a measurement).
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from paci_cli.api import compile_task, robot_for_plan
from paci_cli.human.sensor import SensorOptions
from paci_cli.human.trace import load_trace
from paci_cli.plan.model import CostRef, Plan
from paci_cli.run.loop import RunOptions, RunResult, simulate

ROOT = Path(__file__).resolve().parent.parent
SEG5 = "transfer-A-C"


def _with_costs(plan: Plan, segment: str, costs: dict[str, CostRef]) -> Plan:
    segments = [
        s.model_copy(
            update={
                "behavior": s.behavior.model_copy(update={"costs": {**s.behavior.costs, **costs}})
            }
        )
        if s.id == segment
        else s
        for s in plan.segments
    ]
    return plan.model_copy(update={"segments": segments})


def _run(plan: Plan, robot: object, case: int, **options: object) -> RunResult:
    trace = load_trace(ROOT / "examples" / "traces" / f"case{case}.csv")
    return simulate(
        plan,
        robot,
        trace,
        SensorOptions(),
        RunOptions(confirm_after=2.0, **options),  # type: ignore[arg-type]
    )


def _segment(result: RunResult, segment: str = SEG5) -> dict[str, object]:
    s = result.summary.segment(segment)
    assert s is not None
    switch = s.switches[0].time - s.start if s.switches else None
    return {
        "duration": s.duration,
        "stops": s.stops,
        "stopped_time": s.stopped_time,
        "switch_after": None if switch is None else round(switch, 2),
        "controllers": s.controllers_used,
        "replans": s.replans,
        "reconnects": s.reconnects,
    }


def main() -> None:
    began = time.perf_counter()
    plan = compile_task(ROOT / "examples" / "customization_a.yaml")
    compile_ms = (time.perf_counter() - began) * 1000
    robot = robot_for_plan(plan, "customization_a")
    cases = {k: _run(plan, robot, k) for k in (1, 2, 3)}
    waiting = _run(plan, robot, 3, behaviors={SEG5: "unlimited_time_stop"})
    # case 2 if the robot went around at once: waiting costs at once, reconnect is out
    at_once = _with_costs(
        plan,
        SEG5,
        {
            "stop_and_go": CostRef(base=0.0, dist=0.05, delay=100.0),
            "reconnect": CostRef(base=100.0, dist=0.0, delay=0.0),
        },
    )
    replan_at_once = _run(at_once, robot, 2)
    ends = {k: [round(s.end, 2) for s in r.summary.segments] for k, r in cases.items()}
    index = [s.id for s in plan.segments].index(SEG5)
    three, wait = _segment(cases[3]), _segment(waiting)
    out = {
        "compile_ms (measured, this machine)": round(compile_ms),
        "segments": len(plan.segments),
        "case1": _segment(cases[1]),
        "case2": _segment(cases[2]),
        "case2_replan_at_once": _segment(replan_at_once),
        "case3": three,
        "case3_waiting": wait,
        "case3_disruption_reduction": round(
            (float(wait["duration"]) - float(three["duration"]))  # type: ignore[arg-type]
            / (float(wait["duration"]) - float(_segment(cases[1])["duration"])),  # type: ignore[arg-type]
            3,
        ),
        "case3_time_reduction": round(
            1 - float(three["duration"]) / float(wait["duration"]),  # type: ignore[arg-type]
            3,
        ),
        "fig8_equal_before_segment_5": all(ends[k][:index] == ends[1][:index] for k in (2, 3)),
        "fig8_shift_after_segment_5": {
            k: sorted(
                {round(a - b, 2) for a, b in zip(ends[k][index:], ends[1][index:], strict=True)}
            )
            for k in (2, 3)
        },
        "total_time": {k: r.summary.total_time for k, r in cases.items()},
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
