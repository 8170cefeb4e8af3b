"""Limited time stop: wait for the path to clear, or go around once waiting costs more."""

from __future__ import annotations

from typing import ClassVar, Literal

from paci_cli.behaviors.base import BehaviorSpec, Cost


class LimitedTimeStopBehavior(BehaviorSpec, title="behavior: limited_time_stop"):
    """Stop and go until the delay makes replanning or reconnecting cheaper, then go around."""

    kind: Literal["limited_time_stop"]
    controllers: ClassVar[tuple[str, ...]] = ("stop_and_go", "reconnect", "replan")
    default_costs: ClassVar[dict[str, Cost]] = {
        "stop_and_go": Cost(base=0.0, dist=0.05, delay=1.0),
        "reconnect": Cost(base=3.0, dist=0.15, delay=0.0),
        "replan": Cost(base=3.5, dist=0.15, delay=0.0),
    }


Spec = LimitedTimeStopBehavior
"""The name the registry looks the model up by."""
