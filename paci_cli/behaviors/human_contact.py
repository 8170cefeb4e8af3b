"""Human contact: direct interaction allowed while the robot waits for the confirmation."""

from __future__ import annotations

from typing import ClassVar, Literal

from paci_cli.behaviors.base import BehaviorSpec, Cost


class HumanContactBehavior(BehaviorSpec, title="behavior: human_contact"):
    """Allowed contact during a wait: the distance threshold is off until the confirmation."""

    kind: Literal["human_contact"]
    controllers: ClassVar[tuple[str, ...]] = ("allowed_contact",)
    default_costs: ClassVar[dict[str, Cost]] = {
        "allowed_contact": Cost(base=0.0, dist=0.0, delay=0.0),
    }
    for_waits: ClassVar[bool] = True


Spec = HumanContactBehavior
"""The name the registry looks the model up by."""
