"""What a run reports (``summary.json``, ``events.jsonl``): typed models, one writer, one reader.

Every field is a result of the run's inputs and seed: no wall-clock measurement is part of a
run's results (those stay in :class:`paci_cli.run.loop.RunDiagnostics`), so the same inputs
give the same bytes on any machine and under any load. The committed JSON Schema is
``schemas/run-summary.schema.json``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, SerializerFunctionWrapHandler, model_serializer

if TYPE_CHECKING:
    from paci_cli.human.prediction.separation import PredictionOverride

RUN_SUMMARY_FORMAT: Literal["paci-run"] = "paci-run"
RUN_SUMMARY_VERSION = 2

Status = Literal["completed", "failsafe", "interrupted", "stalled", "timeout"]

EXIT_CODES: dict[str, int] = {
    "completed": 0,
    "failsafe": 4,
    "interrupted": 130,
    "stalled": 1,
    "timeout": 1,
}
"""DESIGN §1: 0 completed, 4 fail-safe, 130 interrupted, 1 stalled or timed out."""


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Switch(_Model):
    """A change of the active controller [s]; costs as compared by the switching logic."""

    time: float
    from_: str = Field(alias="from")
    to: str
    cost_from: float | None = None
    cost_to: float | None = None

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


class SegmentSummary(_Model):
    """One segment as it ran.

    Attributes:
        id, index, kind, behavior: the plan's segment and the behaviour it ran with.
        reaction_distance, inflation_radius: t and R [m].
        stop_distance: the separation at which this segment stops for an obstacle [m]: t,
            or (robot_trajectory_non_restrictive) the cost crossover into stop and go when it is
            closer than t.
        start, end, duration, nominal_duration: [s]. stops: stops for an obstacle;
        stopped_time, delay: [s]. switches: every change of controller.
        controllers_used: in order of first use. min_separation: [m] (None: nobody sensed).
        alerts: times the alarm came on in this segment. replans, reconnects, failed_plans:
        online planning attempts by outcome. planning_time: simulated time planning [s].
        replan_budget: validity checks per attempt [-].
    """

    id: str
    index: int
    kind: str
    behavior: str
    reaction_distance: float
    inflation_radius: float
    stop_distance: float
    start: float
    end: float
    duration: float
    nominal_duration: float
    stops: int
    stopped_time: float
    delay: float
    switches: list[Switch]
    controllers_used: list[str]
    min_separation: float | None
    alerts: int
    replans: int
    reconnects: int
    failed_plans: int
    planning_time: float
    replan_budget: int


class PlanRef(_Model):
    """The plan a run executed: task name, the plan's content sha256, its compile seed."""

    task: str
    sha256: str
    seed: int


class PlanningSummary(_Model):
    """Online planning over the run: attempts, failures, work and simulated time.

    Attributes:
        attempts, failed: attempts and failed ones; validity_checks: their work [-];
        simulated_time: the time they took in the simulation [s]; budget: validity checks per
        attempt (or ``per segment``); latency: ``model`` or the fixed latency [s].
    """

    attempts: int
    failed: int
    validity_checks: int
    simulated_time: float
    budget: int | Literal["per segment"]
    latency: float | Literal["model"]


class PartPredictionError(_Model):
    """How far one part's forecasts were from where it was sensed a horizon later [m].

    Attributes:
        part: the body part. samples: forecasts scored. mean, rms, max: of the error, the mean
            distance of the two predicted capsule ends from the sensed ones [m]. hold_mean: the
            mean error of holding the part where it was instead (no prediction) [m].
    """

    part: str
    samples: int
    mean: float
    rms: float
    max: float
    hold_mean: float


class PredictorError(_Model):
    """The forecasts of one predictor at one horizon [s], scored per part."""

    predictor: str
    horizon: float
    parts: list[PartPredictionError]


class PredictionSummary(_Model):
    """Predicted human motion over the run (docs/prediction.md).

    Attributes:
        predict, horizon: ``--predict`` and ``--horizon`` [s] when given (they replace every
            segment's own); ``None``: the plan's. errors: per (predictor, horizon) in use.
    """

    predict: str | None
    horizon: float | None
    errors: list[PredictorError]

    @classmethod
    def of(
        cls, override: PredictionOverride | None, errors: list[dict[str, Any]]
    ) -> PredictionSummary | None:
        """The summary of a run that predicted; ``None`` when no segment did."""
        if not errors:
            return None
        return cls(
            predict=override.predictor if override else None,
            horizon=override.horizon if override else None,
            errors=[PredictorError.model_validate(e) for e in errors],
        )


class RunSummary(_Model):
    """``summary.json``: the outcome of a run.

    Attributes:
        format, version: ``paci-run`` and the summary format version.
        status: completed / failsafe / interrupted / stalled / timeout; reason: why not
            completed. total_time, nominal_time: [s]. cycles: control cycles. rate: [Hz].
        seed: of the sensor noise and online planners. plan: what ran.
        behavior_overrides: ``--behavior`` per segment id. confirm_after: [s] or None.
        sensor: the sensor settings used. segments: one entry per segment that started.
        planning: online planning over the run. prediction: the predicted human motion and
            its error, when a segment predicted (absent from the file otherwise).
    """

    format: Literal["paci-run"] = RUN_SUMMARY_FORMAT
    version: int = RUN_SUMMARY_VERSION
    status: Status
    reason: str
    total_time: float
    nominal_time: float
    cycles: int
    rate: float
    seed: int
    plan: PlanRef
    behavior_overrides: dict[str, str]
    confirm_after: float | None
    sensor: dict[str, Any] = Field(default_factory=dict)
    segments: list[SegmentSummary]
    planning: PlanningSummary
    prediction: PredictionSummary | None = None

    @model_serializer(mode="wrap")
    def _without_unused_prediction(self, handler: SerializerFunctionWrapHandler) -> Any:
        """Leave ``prediction`` out of runs that did not predict: their files keep their bytes."""
        data = handler(self)
        if isinstance(data, dict) and data.get("prediction", 0) is None:
            data.pop("prediction")
        return data

    @property
    def exit_code(self) -> int:
        """The command's exit code for this status."""
        return EXIT_CODES[self.status]

    def segment(self, segment_id: str) -> SegmentSummary | None:
        """The summary of a segment by id (``None`` when it did not start)."""
        return next((s for s in self.segments if s.id == segment_id), None)

    def to_json(self) -> str:
        """The file's text (stable field order, two-space indent, final newline)."""
        return self.model_dump_json(indent=2, by_alias=True) + "\n"


class Event(BaseModel):
    """One line of ``events.jsonl``: when, in which segment, what; type-specific fields beside.

    Types: segment_start, segment_end, stop, resume, switch, replan, reconnect,
    virtual_collision, alert, contact_enabled, contact_disabled, confirm, failsafe,
    sensor_fault, run_end.
    """

    model_config = ConfigDict(extra="allow", frozen=True)

    time: float
    segment: str
    type: str
