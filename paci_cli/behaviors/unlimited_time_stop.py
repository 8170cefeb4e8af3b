"""Unlimited time stop: wait for the path to clear, however long."""

from __future__ import annotations

from typing import ClassVar, Literal

from paci_cli.behaviors.base import BehaviorSpec, Cost


class UnlimitedTimeStopBehavior(BehaviorSpec, title="behavior: unlimited_time_stop"):
    """Stop and go only: the robot waits for the path to clear, however long it takes."""

    kind: Literal["unlimited_time_stop"]
    controllers: ClassVar[tuple[str, ...]] = ("stop_and_go",)
    default_costs: ClassVar[dict[str, Cost]] = {
        "stop_and_go": Cost(base=0.0, dist=0.05, delay=0.0),
    }


Spec = UnlimitedTimeStopBehavior
"""The name the registry looks the model up by."""
