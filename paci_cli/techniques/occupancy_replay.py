"""The replay of the online module on one building trace (:mod:`.occupancy_prediction`).

The robot follows the retimed path; every sensor period the sensor sees which cells the
operator occupies (the file's timelines); stop and go stops the robot within t and resumes it
beyond t + 2 cm held for 0.2 s; the path rate changes within the joint acceleration limits;
each cycle the behaviour's costs decide whether a detour controller takes over. One control
cycle at a time, except where nothing can change: at rest until the next sensor sample, and
at full speed until the segment ends or the operator comes within t (a stretch at a time).
``tests/test_perf_hov_prediction.py`` holds it to the one-cycle-at-a-time replay.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from paci_cli.behaviors.base import Cost

RESUME_HYSTERESIS = 0.02
"""Stop and go resumes beyond t plus this [m] (``controllers/stop_and_go.py``)."""
RESUME_DWELL = 0.2
"""... held this long [s]."""
SWITCH_DWELL = 0.3
"""A controller stays active at least this long [s] (``run/segment.py``)."""
SWITCH_MARGIN = 0.02
"""A challenger must be cheaper by this fraction (plus 0.01) to take over."""
MIN_DISTANCE = 1e-3
"""Distances below this [m] count as this in the costs."""
DETOUR_CONTROLLERS = ("reconnect", "replan")
"""Controllers that take the robot around the operator."""
EVERY = 5
"""Distances are computed on every fifth trajectory sample (0.05 s at the default step)."""


@dataclass(frozen=True)
class Reaction:
    """How the online module reacts on this segment.

    Attributes:
        reaction: t [m]; the robot stops when the operator is this close.
        costs: the behaviour's cost table (controller -> coefficients).
        sensor_period: time between sensor samples [s].
        control_step: the control cycle [s].
        detour_extra: what going around costs beyond the remaining nominal path [s].
        margin: how far the operator's body reaches beyond the centres of its cells [m].
    """

    reaction: float
    costs: dict[str, Cost]
    sensor_period: float = 0.2
    control_step: float = 0.01
    detour_extra: float = 0.0
    margin: float = 0.02


def occupied_at(
    episodes: np.ndarray, cells: np.ndarray, trace: int, times: np.ndarray
) -> np.ndarray:
    """Boolean (len(times), len(cells)): which of ``cells`` trace ``trace`` occupies when.

    ``times`` are sorted: an occupation covers the times ``start <= time < end`` (less 1e-9),
    a range of indices found by bisection.
    """
    out = np.zeros((len(times), len(cells)), dtype=bool)
    mine = episodes[(episodes[:, 1] == trace) & np.isin(episodes[:, 0], cells)]
    if not len(mine):
        return out
    lo = np.searchsorted(times, mine[:, 2] - 1e-9, side="left")
    hi = np.searchsorted(times, mine[:, 3] - 1e-9, side="left")
    spans = lo < hi
    columns = np.searchsorted(cells, mine[spans, 0])
    counts = np.zeros((len(times) + 1, len(cells)), dtype=np.int64)
    np.add.at(counts, (lo[spans], columns), 1)
    np.add.at(counts, (hi[spans], columns), -1)
    out[:] = np.cumsum(counts, axis=0)[:-1] > 0
    return out


def _cost(cost: Cost, inverse: float, delay: float) -> float:
    """Paper Eq. 1: base + dist / distance + delay coefficient x delay."""
    return cost.base + cost.dist * inverse + cost.delay * delay


def _waiting(
    stop_cost: Cost | None, around: list[Cost], d: float, delay: float, active: float, dt: float
) -> int | None:
    """Cycles at rest before a detour controller takes over; None: no closed form here.

    Stop and go's cost grows with the delay while the robot waits; the detours' costs (without
    a delay term) stay. The first cycle whose stop-and-go cost exceeds the cheapest detour's by
    the switching margin is the switch (after the minimum active time).
    """
    if stop_cost is None or not around:
        return 1 << 30
    if stop_cost.delay <= 0 or any(c.delay != 0 for c in around):
        return None
    inverse = 0.0 if math.isinf(d) else 1.0 / max(d, MIN_DISTANCE)
    best = min(_cost(c, inverse, 0.0) for c in around)
    fixed = stop_cost.base + stop_cost.dist * inverse
    if fixed + stop_cost.delay * delay <= 0:
        return None
    need = ((best + 0.01) / (1.0 - SWITCH_MARGIN) - fixed) / stop_cost.delay
    cycles = max(0, math.floor((need - delay) / dt + 1e-9) + 1)
    dwell = max(0, math.ceil((SWITCH_DWELL - active) / dt - 1e-9))
    return max(cycles, dwell)


def replay(
    episodes: np.ndarray,
    horizon: float | None,
    cells: np.ndarray,
    distances: np.ndarray,
    picks: np.ndarray,
    limits: np.ndarray,
    nominal: float,
    step: float,
    trace: int,
    reaction: Reaction,
    nearest_cells: NearestCells | None = None,
) -> tuple[float, float, bool]:
    """One trace: (segment time, time at rest held by the operator, went around) [s].

    ``nearest_cells``: the distances of ``distances`` to sets of cells, kept across the
    replays of the same path.
    """
    dt = reaction.control_step
    period = reaction.sensor_period
    last_tick = math.inf if horizon is None else horizon
    if not np.any(episodes[:, 1] == trace):
        return nominal, 0.0, False  # the operator never occupies these cells in this trace
    budget = int(10 * nominal / dt) + int(60.0 / dt)  # the run's own time bound
    ticks = np.arange(0.0, budget * dt + period, period)
    seen = occupied_at(episodes, cells, trace, np.minimum(ticks, last_tick))
    if not seen.any():
        return nominal, 0.0, False
    # runs of ticks that sense the same cells; per run, the distance at every path sample to
    # its nearest occupied cell
    changes = np.r_[0, np.nonzero(np.any(seen[1:] != seen[:-1], axis=1))[0] + 1]
    near = _Nearest(nearest_cells or NearestCells(distances), seen[changes])
    nearest = near.lists
    rows = np.searchsorted(changes, np.arange(len(seen)), side="right") - 1
    tick_rows = rows.tolist()
    rate_limits = limits.tolist()
    table = reaction.costs
    stop_cost = table.get("stop_and_go")
    around = [table[name] for name in DETOUR_CONTROLLERS if name in table]
    detours = [(c.base, c.dist, c.delay) for c in around]
    stop_base, stop_dist, stop_delay = stop_cost if stop_cost is not None else (0.0, 0.0, 0.0)
    s = tau = at_rest = delay = 0.0
    sigma, blocked, clear_since, since = 1.0, False, -1.0, 0.0
    last_sample, last_tick_row = len(picks) - 1, len(tick_rows) - 1
    stop_at, resume_beyond = reaction.reaction, reaction.reaction + RESUME_HYSTERESIS
    per_sample, per_pick, per_tick = 1.0 / step, 1.0 / (step * EVERY), 1.0 / period
    end = nominal - 1e-9
    cruise = _Cruise(dt, end, per_pick, per_tick, last_sample, last_tick_row, rows, near, stop_at)
    done = 0  # control cycles of the budget spent
    while done < budget:
        if not blocked and sigma == 1.0:  # at full speed: on to the end or the operator
            cycles, s, tau = cruise.run(s, tau, budget - done)
            done += cycles
            if done >= budget:
                break
        if s >= end:
            return tau, at_rest, False
        here = int(s * per_sample + 0.5)
        sample = int(s * per_pick + 0.5)
        sample = sample if sample < last_sample else last_sample
        tick = int(tau * per_tick + 1e-9)
        row = tick_rows[tick if tick < last_tick_row else last_tick_row]
        d = (nearest[row] or near.fill(row))[sample]
        if blocked and sigma <= 0.0 and d <= resume_beyond:
            # at rest and held until the next sensor sample: jump there (or to the switch)
            wait = _waiting(stop_cost, around, d, delay, tau - since, dt)
            n = max(1, math.ceil(((tick + 1) * period - tau) / dt - 1e-9))
            if wait is not None and wait < n:
                tau, at_rest = tau + wait * dt, at_rest + wait * dt
                return tau + (nominal - s) + reaction.detour_extra, at_rest, True
            if wait is not None or not around:
                tau, at_rest, delay = tau + n * dt, at_rest + n * dt, delay + n * dt
                done += 1
                continue
        if blocked and stop_cost is not None and around and tau - since >= SWITCH_DWELL:
            inverse = 0.0 if math.isinf(d) else 1.0 / max(d, MIN_DISTANCE)
            current = stop_base + stop_dist * inverse + stop_delay * delay  # _cost, inline
            best = min([base + dist * inverse + late * delay for base, dist, late in detours])
            if best < current - (SWITCH_MARGIN * abs(current) + 0.01):
                # stop (if still moving), plan, go around: the rest of the path plus the extra
                stopping = sigma / rate_limits[here]
                return tau + stopping + (nominal - s) + reaction.detour_extra, at_rest, True
        if d <= stop_at:
            blocked, clear_since = True, -1.0
        elif blocked:
            if d > resume_beyond:
                if clear_since < 0:
                    clear_since = tau
                if tau - clear_since >= RESUME_DWELL:
                    blocked = False
            else:
                clear_since = -1.0
        change = rate_limits[here] * dt
        if blocked:
            sigma = sigma - change if sigma > change else 0.0
            if sigma <= 0.0:
                at_rest += dt
                delay += dt
        elif sigma < 1.0:
            sigma = sigma + change if sigma + change < 1.0 else 1.0
        s += sigma * dt
        tau += dt
        done += 1
    return tau, at_rest, False


class NearestCells:
    """Per set of occupied cells, the distance at every path sample to the nearest one [m].

    Shared by the replays of one path on every trace; each set computed when first needed.
    """

    def __init__(self, distances: np.ndarray) -> None:
        self.distances = distances
        self.known: dict[bytes, tuple[np.ndarray, list[float]]] = {}

    def of(self, cells: np.ndarray) -> tuple[np.ndarray, list[float]]:
        """The distances to the nearest of ``cells`` (a mask over the columns), twice."""
        key = cells.tobytes()
        found = self.known.get(key)
        if found is None:
            values = (
                self.distances[:, cells].min(axis=1)
                if cells.any()
                else np.full(len(self.distances), np.inf)
            )
            found = self.known[key] = (values, values.tolist())
        return found


class _Nearest:
    """Distances to the nearest occupied cell, per run of ticks that see the same cells.

    Per run, the distance at every path sample [m], computed when the replay first needs it.
    """

    def __init__(self, cells: NearestCells, seen: np.ndarray) -> None:
        self.cells, self.seen = cells, seen
        self.values = np.full((len(seen), len(cells.distances)), np.inf)
        self.lists: list[list[float] | None] = [None] * len(seen)

    def fill(self, row: int) -> list[float]:
        """The distances of run ``row`` (computed now if not yet)."""
        values = self.lists[row]
        if values is None:
            self.values[row], values = self.cells.of(self.seen[row])
            self.lists[row] = values
        return values

    def at(self, rows: np.ndarray, samples: np.ndarray) -> np.ndarray:
        """The distances of runs ``rows`` at path samples ``samples`` (element by element)."""
        for row in np.unique(rows).tolist():
            if self.lists[row] is None:
                self.fill(row)
        picked: np.ndarray = self.values[rows, samples]
        return picked


@dataclass(frozen=True)
class _Cruise:
    """The replay's cycles at full speed, unblocked, a stretch at a time (numpy).

    At full speed and not held the replay's only change per cycle is ``s += dt`` and
    ``tau += dt`` until the segment ends or an occupied cell comes within t: the same sums
    (``np.add.accumulate`` adds in order) and the same tests on whole arrays.
    """

    dt: float
    end: float
    per_pick: float
    per_tick: float
    last_sample: int
    last_tick_row: int
    rows: np.ndarray
    near: _Nearest
    stop_at: float

    def run(self, s: float, tau: float, left: int) -> tuple[int, float, float]:
        """(cycles, s, tau) at the first cycle that ends the segment or stops the robot.

        At most ``left`` cycles; the state returned is the one that cycle starts from.
        """
        dt = self.dt
        count = min(left, int(max(0.0, self.end - s) / dt) + 2)
        increments = np.full(count + 1, dt)
        increments[0] = s
        s_at = np.add.accumulate(increments)
        increments[0] = tau
        tau_at = np.add.accumulate(increments)
        samples = np.minimum(
            (s_at[:count] * self.per_pick + 0.5).astype(np.int64), self.last_sample
        )
        ticks = np.minimum(
            (tau_at[:count] * self.per_tick + 1e-9).astype(np.int64), self.last_tick_row
        )
        event = (s_at[:count] >= self.end) | (
            self.near.at(self.rows[ticks], samples) <= self.stop_at
        )
        k = int(np.argmax(event)) if event.any() else count
        return k, float(s_at[k]), float(tau_at[k])
