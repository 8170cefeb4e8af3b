"""What the online loop asks: the separation to the humans as predicted over a horizon.

One :class:`PredictedSeparation` per run folds every sensor sample into one predictor per
kind in use, keeps the swept capsules of the current segment's setting (recomputed once per
sample) in its own distance query, and scores every (predictor, horizon) in use against the
samples that follow (:mod:`.tracking`). A setting with the ``none`` predictor or a zero
horizon is inactive: the loop then uses the sensed separation as it is.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any, Protocol

from paci_cli.human.prediction import PREDICTORS, create
from paci_cli.human.prediction.base import Predictor
from paci_cli.human.prediction.swept import swept_capsules
from paci_cli.human.prediction.tracking import ErrorTracker
from paci_cli.human.sensor import SensorReading
from paci_cli.kin.collision import DistanceQuery
from paci_cli.kin.robot import FloatArray

MAX_HORIZON = 10.0
"""Longest horizon accepted [s]."""


@dataclass(frozen=True, slots=True)
class PredictionSetting:
    """Which predictor forecasts over which horizon [s]; ``none`` or 0 s: no prediction."""

    predictor: str = "none"
    horizon: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.horizon) and 0.0 <= self.horizon <= MAX_HORIZON):
            raise ValueError(f"horizon {self.horizon!r} s must be within 0..{MAX_HORIZON:g} s")
        if self.predictor not in PREDICTORS:
            close = PREDICTORS.suggest(self.predictor)
            hint = f" (did you mean '{close}'?)" if close else ""
            known = ", ".join(PREDICTORS.kinds())
            raise ValueError(f"unknown predictor '{self.predictor}'{hint}; known: {known}")

    @property
    def active(self) -> bool:
        """True when this setting changes the separation the behaviour sees."""
        return self.predictor != "none" and self.horizon > 0.0

    def label(self) -> str:
        """``kalman@0.5s`` style, for tables."""
        return f"{self.predictor}@{self.horizon:g}s"


@dataclass(frozen=True, slots=True)
class PredictionOverride:
    """``--predict MODEL`` / ``--horizon SECONDS``: replace every segment's own (``None``: keep)."""

    predictor: str | None = None
    horizon: float | None = None

    def __post_init__(self) -> None:
        PredictionSetting(self.predictor or "none", 0.0 if self.horizon is None else self.horizon)


class PredictsFrom(Protocol):
    """Where a segment's own setting comes from (a plan's resolved behaviour)."""

    @property
    def predictor(self) -> str:
        """Predictor kind."""
        ...

    @property
    def horizon(self) -> float:
        """Horizon [s]."""
        ...


def override_of(predictor: str | None, horizon: float | None) -> PredictionOverride | None:
    """``--predict`` / ``--horizon`` as an override (``None`` when neither is given).

    Raises:
        UserError: an unknown predictor or a horizon outside 0..10 s (located at its option).
    """
    from paci_cli.errors import Diagnostic, UserError

    if predictor is None and horizon is None:
        return None
    known = ", ".join(PREDICTORS.kinds())
    problems = []
    if predictor is not None and predictor not in PREDICTORS:
        close = PREDICTORS.suggest(predictor)
        hint = f"did you mean '{close}'? (known: {known})" if close else f"known: {known}"
        message = f"--predict: unknown predictor '{predictor}'"
        problems.append(Diagnostic("--predict", 0, 0, "run-option", message, hint))
    if horizon is not None and not (math.isfinite(horizon) and 0 <= horizon <= MAX_HORIZON):
        message = f"--horizon {horizon:g} s must be within 0..{MAX_HORIZON:g} s"
        problems.append(Diagnostic("--horizon", 0, 0, "run-option", message))
    if problems:
        raise UserError(problems[0].message, problems)
    return PredictionOverride(predictor, horizon)


def resolve(behavior: PredictsFrom, override: PredictionOverride | None) -> PredictionSetting:
    """A segment's setting: the override's fields where given, else the behaviour's.

    Raises:
        UserError: the plan names a predictor no installed module registers.
    """
    predictor, horizon = behavior.predictor, behavior.horizon
    if override is not None:
        predictor = override.predictor if override.predictor is not None else predictor
        horizon = override.horizon if override.horizon is not None else horizon
    try:
        return PredictionSetting(predictor, horizon)
    except ValueError as exc:
        from paci_cli.errors import Diagnostic, UserError

        raise UserError(str(exc), [Diagnostic("plan", 0, 0, "run-option", str(exc))]) from None


class PredictedSeparation:
    """The minimum robot-human separation over each segment's horizon, per control cycle.

    Args:
        query: the loop's distance query (its robot, payload and carrying state are mirrored).
        noise: the source's measurement noise, ±[m] per coordinate.
        settings: every setting the run may use (the predictors and error trackers to keep).
    """

    def __init__(
        self, query: DistanceQuery, noise: float, settings: Iterable[PredictionSetting]
    ) -> None:
        self.loop_query = query
        active = sorted({s for s in settings if s.active}, key=lambda s: (s.predictor, s.horizon))
        self.predictors: dict[str, Predictor] = {}
        self.trackers: dict[PredictionSetting, ErrorTracker] = {}
        for setting in active:
            if setting.predictor not in self.predictors:
                self.predictors[setting.predictor] = create(setting.predictor, noise)
            self.trackers[setting] = ErrorTracker(setting.horizon)
        self._query: DistanceQuery | None = None
        self._placed: tuple[int, PredictionSetting] | None = None
        self._sample = -1

    @property
    def enabled(self) -> bool:
        """True when some segment of the run predicts."""
        return bool(self.trackers)

    def observe(self, reading: SensorReading) -> None:
        """Fold a new sensor sample into every predictor; score the forecasts it reaches."""
        if not self.enabled or reading.sample < 0:
            return
        self._sample = reading.sample
        for tracker in self.trackers.values():
            tracker.observe(reading.stamp, reading.names, reading.capsules)
        for predictor in self.predictors.values():
            predictor.observe(reading.stamp, reading.names, reading.capsules)
        for setting, tracker in self.trackers.items():
            tracker.forecast(self.predictors[setting.predictor].motion())

    def distance(self, setting: PredictionSetting, q: FloatArray, sensed: float) -> float:
        """The smallest separation over ``setting``'s horizon [m] (``sensed`` when inactive)."""
        if not setting.active or self._sample < 0:
            return sensed
        predictor = self.predictors[setting.predictor]
        if self._query is None:
            self._query = DistanceQuery(self.loop_query.robot, self.loop_query.payload_radius)
        query = self._query
        if self._placed != (self._sample, setting):
            query.set_capsules(
                swept_capsules(predictor.motion(), setting.horizon, predictor.uncertain)
            )
            self._placed = (self._sample, setting)
        if query.carrying != self.loop_query.carrying:
            query.set_carrying(self.loop_query.carrying)
        return min(sensed, query.distance(q))

    def summary(self) -> list[dict[str, Any]]:
        """Per (predictor, horizon) in use, each part's forecast error against later samples."""
        out = []
        for setting, tracker in self.trackers.items():
            parts = [
                {
                    "part": name,
                    "samples": error.count,
                    "mean": round(error.mean, 5),
                    "rms": round(error.rms, 5),
                    "max": round(error.largest, 5),
                    "hold_mean": round(error.hold_mean, 5),
                }
                for name, error in sorted(tracker.parts.items())
            ]
            out.append({"predictor": setting.predictor, "horizon": setting.horizon, "parts": parts})
        return out
