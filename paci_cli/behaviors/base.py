"""The common shape of a behaviour: its controllers, cost table and safety distances.

Cost of a controller (paper Eq. 1): ``base + dist / distance + delay * delay_s``, with distance the
minimum robot-human separation [m] and ``delay_s`` the time spent stopped by an obstacle in this
segment [s] (the paper counts control cycles; paci uses seconds so a table does not depend on the
control rate).
"""

from __future__ import annotations

from typing import Annotated, ClassVar, NamedTuple

from pydantic import Field, field_validator
from pydantic_core import PydanticCustomError

from paci_cli.formats.common import NonNegativeFloat, PlanningBudget, PositiveFloat, StrictModel
from paci_cli.formats.distances import SafetyDistances
from paci_cli.registry import did_you_mean

Horizon = Annotated[float, Field(ge=0.0, le=10.0, allow_inf_nan=False)]
"""How far ahead the predicted separation looks [s] (0: no prediction)."""


class Cost(NamedTuple):
    """Coefficients of one controller's cost: base [-], dist [m], delay [1/s]."""

    base: float
    dist: float
    delay: float


class CostOverride(StrictModel):
    """Coefficients a task file overrides; omitted ones keep the behaviour's defaults."""

    base: float | None = None
    dist: NonNegativeFloat | None = None
    delay: NonNegativeFloat | None = None


class BehaviorSpec(StrictModel):
    """Base of the behaviour models; ``kind`` is the discriminator.

    Distances left out take the task's ``defaults``.
    """

    kind: str
    reaction_distance: PositiveFloat | None = None
    """t [m]: stop when the separation drops to it."""
    inflation_radius: PositiveFloat | None = None
    """R [m]: clearance replanned paths keep from the obstacle."""
    emergency_distance: PositiveFloat | None = None
    """[m]: below it the fail-safe takes over."""
    alert_distance: PositiveFloat | None = None
    """[m]: the alert sounds within it."""
    replan_budget: PlanningBudget | None = None
    """Validity checks one online replan/reconnect attempt may spend [-] (else the default)."""
    costs: dict[str, CostOverride] = Field(default_factory=dict)
    predictor: str | None = None
    """Predictor of the human's motion for this segment's distances (else the default); the
    task model checks the name against the registered predictors."""
    horizon: Horizon | None = None
    """[s]: distances are the minimum over the predicted motion this far ahead (else the
    default)."""

    controllers: ClassVar[tuple[str, ...]] = ()
    default_costs: ClassVar[dict[str, Cost]] = {}
    for_waits: ClassVar[bool] = False
    """True for a behaviour that supervises waits (and only waits): the robot stands still
    and contact is allowed. Every other behaviour supervises motions."""

    @classmethod
    def kind_name(cls) -> str:
        """The ``kind`` value of this model."""
        annotation = cls.model_fields["kind"].annotation
        return str(annotation.__args__[0])  # type: ignore[union-attr]

    @field_validator("costs")
    @classmethod
    def _known_controllers(cls, costs: dict[str, CostOverride]) -> dict[str, CostOverride]:
        for name in costs:
            if name not in cls.controllers:
                close = did_you_mean(name, list(cls.controllers))
                raise PydanticCustomError(
                    "unknown-controller",
                    "{kind} has no controller '{name}' (it uses: {controllers})",
                    {
                        "kind": cls.kind_name(),
                        "name": name,
                        "key": name,
                        "controllers": ", ".join(cls.controllers),
                        "hint": f"did you mean '{close}'?" if close else None,
                    },
                )
        return costs

    def distances(self, defaults: SafetyDistances) -> SafetyDistances:
        """This behaviour's distances, falling back to the task's defaults [m]."""
        return SafetyDistances(
            self.reaction_distance if self.reaction_distance is not None else defaults.reaction,
            self.inflation_radius if self.inflation_radius is not None else defaults.inflation,
            self.emergency_distance if self.emergency_distance is not None else defaults.emergency,
            self.alert_distance if self.alert_distance is not None else defaults.alert,
        )

    def prediction(self, predictor: str, horizon: float) -> tuple[str, float]:
        """This behaviour's predictor and horizon [s], falling back to the given defaults."""
        return (
            self.predictor if self.predictor is not None else predictor,
            self.horizon if self.horizon is not None else horizon,
        )

    def cost_table(self) -> dict[str, Cost]:
        """The resolved cost table: defaults with this file's overrides applied."""
        table = dict(self.default_costs)
        for name, override in self.costs.items():
            base = table[name]
            table[name] = Cost(
                base.base if override.base is None else override.base,
                base.dist if override.dist is None else override.dist,
                base.delay if override.delay is None else override.delay,
            )
        return table
