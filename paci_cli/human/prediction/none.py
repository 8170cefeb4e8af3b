"""No prediction: the parts stay where they were last sensed (paci's behaviour without one)."""

from __future__ import annotations

from typing import ClassVar

from paci_cli.human.prediction.base import EMPTY_MOTION, Motion, still
from paci_cli.kin.collision import CapsuleSet


class NoPrediction:
    """The parts stay where they were last sensed: distances are today's."""

    kind: ClassVar[str] = "none"
    uncertain: ClassVar[bool] = False

    def __init__(self, noise: float = 0.0) -> None:
        self._motion = EMPTY_MOTION

    def observe(self, stamp: float, names: tuple[str, ...], capsules: CapsuleSet) -> None:
        """Keep the sample as it is."""
        self._motion = still(stamp, names, capsules)

    def motion(self) -> Motion:
        """The last sample, standing still."""
        return self._motion


Predictor = NoPrediction
"""The name the registry looks the class up by."""
