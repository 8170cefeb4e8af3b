"""The tunables of one online run (``paci run`` options as a value)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from paci_cli.human.prediction.separation import PredictionOverride
from paci_cli.run.replanning import OnlinePlanning


@dataclass(frozen=True)
class RunOptions:
    """Tunables of :func:`run_plan`.

    Attributes:
        rate: control rate [Hz].
        seed: seed of the online planners.
        max_time: the run ends (``timeout``) after this much simulated time [s]; ``None``:
            ten times the plan's nominal duration plus 60 s.
        behaviors: per segment id, a behaviour kind that replaces the plan's (with its default
            cost table and the plan's distances), e.g. to compare with ``unlimited_time_stop``.
        online_planning: the replan/reconnect planner settings.
        planning_budget: validity checks per online planning attempt for every segment
            (``--planning-budget``); ``None``: each segment's ``replan_budget`` from the plan.
        wait_for_enter: called at a wait without a confirm left in the trace; returns when
            the operator pressed ENTER (``--interactive``); ``None``: the run ends ``stalled``.
        confirm_after: an emulated operator who confirms every wait this long after it
            starts [s] (the trace's confirm events are then not used); ``None``: the k-th
            confirm of the trace ends the k-th wait (at once if it came before the wait).
        prediction: ``--predict`` / ``--horizon``, replacing every segment's own predictor and
            horizon; ``None``: the plan's.
        shortcut_rest: cycles that keep a robot at rest skip the controller's update and the
            follower's step when neither can change anything (the same results, cheaper);
            ``False`` runs every step in full (tests compare the two).
        fast_forward: with ``shortcut_rest``, the cycles of a held robot beside an unchanged
            sensor sample, with nothing due, run at once (:mod:`paci_cli.run.hold`; the same
            results); ``False`` runs each through the loop.
    """

    rate: float = 100.0
    seed: int = 0
    max_time: float | None = None
    behaviors: dict[str, str] = field(default_factory=dict)
    online_planning: OnlinePlanning = field(default_factory=OnlinePlanning)
    planning_budget: int | None = None
    wait_for_enter: Callable[[str], None] | None = None
    confirm_after: float | None = None
    prediction: PredictionOverride | None = None
    shortcut_rest: bool = True
    fast_forward: bool = True

    def __post_init__(self) -> None:
        if not 1.0 <= self.rate <= 10_000.0:
            raise ValueError("rate must be within 1..10000 Hz")
        if self.planning_budget is not None and self.planning_budget < 1:
            raise ValueError("the planning budget must be at least one validity check")
