"""Prediction error: each forecast scored against the sample that arrives a horizon later.

A forecast made from the sample at ``s`` for a horizon ``h`` is scored once, at the first
later sample whose stamp ``s'`` is at least ``s + h``: the forecast is evaluated at the lead
``s' - s`` and each part's error is the mean distance of its two predicted capsule ends from the
sensed ones [m]. Beside it, the error of holding the part where it was (no prediction), so a
summary says what the predictor gained.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from paci_cli.human.prediction.base import Motion
from paci_cli.kin.collision import CapsuleSet


@dataclass
class PartError:
    """Accumulated errors of one part [m]: count, sums, squares, the largest; hold's sum."""

    count: int = 0
    total: float = 0.0
    squares: float = 0.0
    largest: float = 0.0
    hold_total: float = 0.0

    def add(self, error: float, hold: float) -> None:
        """Count one scored forecast."""
        self.count += 1
        self.total += error
        self.squares += error * error
        self.largest = max(self.largest, error)
        self.hold_total += hold

    @property
    def mean(self) -> float:
        """Mean error [m]."""
        return self.total / self.count if self.count else 0.0

    @property
    def rms(self) -> float:
        """Root mean square error [m]."""
        return math.sqrt(self.squares / self.count) if self.count else 0.0

    @property
    def hold_mean(self) -> float:
        """Mean error of holding the part still over the same leads [m]."""
        return self.hold_total / self.count if self.count else 0.0


class ErrorTracker:
    """Scores the forecasts of one predictor at one horizon ``h`` [s] against later samples."""

    def __init__(self, horizon: float) -> None:
        if not (math.isfinite(horizon) and horizon > 0):
            raise ValueError(f"horizon {horizon!r} s must be > 0 to be scored")
        self.horizon = horizon
        self.parts: dict[str, PartError] = {}
        self._pending: deque[Motion] = deque()

    def observe(self, stamp: float, names: tuple[str, ...], capsules: CapsuleSet) -> None:
        """Score every pending forecast whose horizon this sample reaches."""
        index = {name: k for k, name in enumerate(names)}
        while self._pending and self._pending[0].stamp + self.horizon <= stamp + 1e-9:
            motion = self._pending.popleft()
            lead = stamp - motion.stamp
            predicted = motion.at(lead)
            for row, name in enumerate(motion.names):
                k = index.get(name)
                if k is None:
                    continue
                seen = np.array([capsules.starts[k], capsules.ends[k]])
                guess = np.array([predicted.starts[row], predicted.ends[row]])
                held = np.array([motion.starts[row], motion.ends[row]])
                error = float(np.mean(np.linalg.norm(guess - seen, axis=1)))
                hold = float(np.mean(np.linalg.norm(held - seen, axis=1)))
                self.parts.setdefault(name, PartError()).add(error, hold)

    def forecast(self, motion: Motion) -> None:
        """Keep a forecast (made after the predictor folded in its sample) to score later."""
        if len(motion.names) > 0:
            self._pending.append(motion)
