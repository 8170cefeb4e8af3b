"""How long an online planning attempt takes on the robot's controller, from the work it did.

A simulated run must not depend on how fast the computer running it is, yet planning is not
free on a real controller: while a detour is computed the robot stays stopped. The latency of
an attempt is therefore modelled from its work — validity checks and retiming gridpoints — at
costs measured once per robot model (``make bench`` measures them again:
``benchmarks/results.json``, ``run.latency_model_fit``).

    latency = setup + checks · cost_per_check + gridpoints · cost_per_gridpoint
"""

from __future__ import annotations

from dataclasses import dataclass

SETUP = 0.03e-3
"""Fixed cost of an attempt [s]: placing the human in the kept collision worlds, the goal
check's set-up (the worlds are no longer built per attempt: that was most of the 0.2 ms)."""

COST_PER_GRIDPOINT = 100e-6
"""Retiming per TOPP-RA gridpoint [s]: densifying, the spline, TOPP-RA and the dense limit
check together (TOPP-RA alone is ~15 µs, PITFALLS.md)."""

CHECK_COST_PER_PAIR = 0.073e-6
"""Collision check cost per collision pair [s], fitted on the e.DO's capsule model."""

CHECK_COST_OVERHEAD = 2.0e-6
"""Cost of a validity check besides its pairs [s]: the Python callback, FK, placements."""

MEASURED_CHECK_COST = {"edo": 5.6e-6}
"""Cost of one validity check [s] measured per built-in robot model on the reference machine
(2-core x86-64; a padded check against the scene and two inflated human capsules).

The three costs were first fitted (least squares of wall time on checks and gridpoints) over
the online attempts of 12 long obstructions of customization A's segment 5 — 7.4 µs per
check, 101 µs per gridpoint, 0.15 ms setup. The attempts then got cheaper (one pair of
collision worlds kept per scene, the human moved in place; a cheaper endpoint test): refitted
on the 112 attempts of the paper campaign's 45 grid points (CPU time, least of 3 runs each,
old and new code interleaved on the same loaded machine), a check costs 0.75 of what it did
(6.9 against 9.2 µs there) and the setup fell from 0.6 to under 0.1 ms; the idle figures
above scaled by those ratios give 5.6 µs and 0.03 ms. Retiming is unchanged (100 µs per
gridpoint). ``make bench`` refits them (``run.latency_model_fit``) so a drift shows."""


@dataclass(frozen=True, slots=True)
class LatencyModel:
    """Simulated duration of an online planning attempt from its work.

    Attributes:
        setup: fixed cost per attempt [s].
        per_check: cost of one validity check [s].
        per_gridpoint: cost of one retiming gridpoint [s].
    """

    setup: float = SETUP
    per_check: float = MEASURED_CHECK_COST["edo"]
    per_gridpoint: float = COST_PER_GRIDPOINT

    def __post_init__(self) -> None:
        if min(self.setup, self.per_check, self.per_gridpoint) < 0:
            raise ValueError("latency costs must be >= 0")

    def latency(self, checks: int, gridpoints: int) -> float:
        """Simulated duration [s] of an attempt that did this work."""
        return self.setup + checks * self.per_check + gridpoints * self.per_gridpoint

    @classmethod
    def fixed(cls, seconds: float) -> LatencyModel:
        """Every attempt takes ``seconds`` [s], whatever its work (``--planning-latency S``)."""
        if seconds < 0:
            raise ValueError("a planning latency must be >= 0 s")
        return cls(setup=seconds, per_check=0.0, per_gridpoint=0.0)

    @classmethod
    def for_robot(cls, name: str, collision_pairs: int) -> LatencyModel:
        """The model of a robot: its measured check cost, else one estimated from its pairs."""
        per_check = MEASURED_CHECK_COST.get(name)
        if per_check is None:
            per_check = CHECK_COST_OVERHEAD + CHECK_COST_PER_PAIR * collision_pairs
        return cls(per_check=per_check)


def parse_latency(text: str) -> float | None:
    """``model`` → None (the robot's model); ``0`` or a number of seconds → that value [s].

    Raises:
        ValueError: neither ``model`` nor a non-negative number.
    """
    if text.strip().lower() == "model":
        return None
    value = float(text)
    if not value >= 0 or value == float("inf"):
        raise ValueError(f"{text!r}: a planning latency is 'model' or seconds >= 0")
    return value
