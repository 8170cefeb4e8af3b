"""``--behavior SEGMENT=KIND``: running a segment with another behaviour than the plan's."""

from __future__ import annotations

from paci_cli.behaviors import BEHAVIORS
from paci_cli.errors import Diagnostic, UserError
from paci_cli.plan.model import BehaviorRef, CostRef, Plan
from paci_cli.registry import did_you_mean


def override_behavior(plan_behavior: BehaviorRef, kind: str) -> BehaviorRef:
    """The plan's behaviour replaced by ``kind`` with its default cost table (same distances)."""
    spec = BEHAVIORS.get(kind)
    return plan_behavior.model_copy(
        update={
            "kind": kind,
            "controllers": list(spec.controllers),
            "costs": {
                k: CostRef(base=c.base, dist=c.dist, delay=c.delay)
                for k, c in spec.default_costs.items()
            },
        }
    )


def check_overrides(plan: Plan, behaviors: dict[str, str]) -> None:
    """Refuse overrides naming unknown segments or behaviours, or unsafe combinations."""
    ids = {s.id: s for s in plan.segments}
    problems = []
    for segment, kind in behaviors.items():
        if segment not in ids:
            close = did_you_mean(segment, list(ids))
            problems.append(
                Diagnostic(
                    "--behavior",
                    0,
                    0,
                    "run-option",
                    f"--behavior {segment}={kind}: the plan has no segment '{segment}'",
                    f"did you mean '{close}'?" if close else None,
                )
            )
        elif kind not in BEHAVIORS:
            close = BEHAVIORS.suggest(kind)
            problems.append(
                Diagnostic(
                    "--behavior",
                    0,
                    0,
                    "run-option",
                    f"--behavior {segment}={kind}: no behaviour '{kind}'",
                    f"did you mean '{close}'?"
                    if close
                    else "behaviours: " + ", ".join(BEHAVIORS.kinds()),
                )
            )
        elif ids[segment].is_wait != BEHAVIORS.get(kind).for_waits:
            problems.append(
                Diagnostic(
                    "--behavior",
                    0,
                    0,
                    "run-option",
                    f"--behavior {segment}={kind}: "
                    + (
                        "a wait takes a behaviour for waits"
                        if ids[segment].is_wait
                        else f"{kind} is a behaviour for waits only"
                    ),
                    "for waits: " + ", ".join(b.kind for b in BEHAVIORS if b.value.for_waits),
                )
            )
    if problems:
        raise UserError(problems[0].message, problems)
