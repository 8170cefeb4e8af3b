"""A forecast over a horizon as capsules: the space each part may sweep from now to now+h.

Each part's capsule is placed at evenly spaced leads from 0 to the horizon (enough of them that
an end moves at most the part's radius per step, at most :data:`MAX_STEPS` steps), each copy
inflated by half its part's step (so the union contains the capsule at every lead in between,
not only at the sampled ones) and, for a predictor with an uncertainty, by ``confidence``
times the uncertainty the forecast adds at its lead, ``sqrt(σ²(τ) − σ²(0))`` (the sensed
capsule at lead 0 is taken as it is, as without prediction). The distance to the union is
thus never more than the minimum predicted separation over the horizon, and at most half a
radius less.
"""

from __future__ import annotations

import math

import numpy as np

from paci_cli.human.prediction.base import Motion
from paci_cli.kin.collision import CapsuleSet

MAX_STEPS = 16
"""Most lead steps per horizon (work bound: the capsule count is parts × (steps + 1))."""

CONFIDENCE = 1.0
"""Standard deviations of the forecast's added uncertainty the capsules are inflated by [-]."""


def lead_steps(motion: Motion, horizon: float) -> int:
    """Steps over the horizon so that consecutive copies of every part overlap [-]."""
    if horizon <= 0 or len(motion.names) == 0:
        return 0
    travel = motion.speed * horizon
    spacing = np.maximum(motion.radii, 1e-3)
    steps = math.ceil(float(np.max(travel / spacing)) - 1e-9)
    return min(max(steps, 1), MAX_STEPS)


def swept_capsules(
    motion: Motion, horizon: float, uncertain: bool, confidence: float = CONFIDENCE
) -> CapsuleSet:
    """The parts' capsules from the sample to ``horizon`` seconds after it [m]."""
    steps = lead_steps(motion, horizon)
    if steps == 0:
        return motion.at(0.0)
    step_travel = 0.5 * motion.speed * horizon / steps
    floor = motion.sigma(0.0) ** 2
    starts, ends, radii = [], [], []
    for k in range(steps + 1):
        lead = horizon * k / steps
        capsules = motion.at(lead)
        added = np.sqrt(np.maximum(motion.sigma(lead) ** 2 - floor, 0.0))
        inflation = confidence * added if uncertain else 0.0
        starts.append(capsules.starts)
        ends.append(capsules.ends)
        radii.append(capsules.radii + step_travel + inflation)
    return CapsuleSet(np.concatenate(starts), np.concatenate(ends), np.concatenate(radii))
