"""The faster occupancy replay gives the numbers of the one-cycle-at-a-time replay, exactly.

The oracle below is the replay of :mod:`paci_cli.techniques.occupancy_replay` as it was first
written (one control cycle per step, one occupation at a time); the module's replay
must give the same times, stops and detours, bit for bit, on random traces and paths.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.behaviors.base import Cost
from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.techniques import occupancy_prediction as prediction
from paci_cli.techniques import occupancy_replay
from paci_cli.techniques.occupancy_replay import (
    DETOUR_CONTROLLERS,
    EVERY,
    MIN_DISTANCE,
    RESUME_DWELL,
    RESUME_HYSTERESIS,
    SWITCH_DWELL,
    SWITCH_MARGIN,
    Reaction,
    _cost,
    _waiting,
)

TRACES = 4


def _case(seed: int, cells: int, episodes: int, samples: int):
    """Random episodes, distances along a path and rate limits (seeded)."""
    rng = np.random.default_rng(seed)
    starts = np.round(rng.uniform(-2.0, 25.0, episodes), 2)
    rows = np.column_stack(
        [
            rng.integers(0, cells + 2, episodes),  # a few cells that are not on the path
            rng.integers(0, TRACES, episodes),
            starts,
            starts + np.round(rng.exponential(3.0, episodes), 2),
        ]
    ).astype(float)
    picks = np.unique(np.r_[np.arange(0, samples, EVERY), samples - 1])
    distances = rng.uniform(-0.02, 0.4, (len(picks), cells))
    limits = rng.uniform(0.5, 20.0, samples)
    return rows, picks, distances, limits


def _costs(kind: str) -> dict[str, Cost]:
    stop = Cost(base=1.0, dist=0.05, delay=0.5 if kind != "flat" else 0.0)
    table = {"stop_and_go": stop}
    if kind != "alone":
        table["replan"] = Cost(base=3.0, dist=0.1, delay=0.0)
        table["reconnect"] = Cost(base=2.5, dist=0.2, delay=0.1 if kind == "delayed" else 0.0)
    return table


@settings(max_examples=150, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    cells=st.integers(1, 6),
    episodes=st.integers(0, 30),
    samples=st.integers(2, 700),
    kind=st.sampled_from(["detours", "alone", "flat", "delayed"]),
    period=st.sampled_from([0.2, 0.1, 0.05, 1 / 3]),
    horizon=st.sampled_from([None, 20.0, 3.5]),
)
def test_the_replay_is_the_one_cycle_at_a_time_replay(
    seed, cells, episodes, samples, kind, period, horizon
):
    rows, picks, distances, limits = _case(seed, cells, episodes, samples)
    relevant = np.arange(cells)
    step = 0.01
    nominal = (samples - 1) * step
    reaction = Reaction(0.1, _costs(kind), period, detour_extra=1.3)
    for trace in range(TRACES):
        args = (rows, horizon, relevant, distances, picks, limits, nominal, step, trace, reaction)
        assert occupancy_replay.replay(*args) == replay(*args)


@settings(max_examples=100, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), episodes=st.integers(0, 40))
def test_occupations_are_those_of_the_one_at_a_time_test(seed, episodes):
    rows, _, _, _ = _case(seed, 5, episodes, 10)
    cells = np.array([0, 2, 3, 6])
    times = np.minimum(np.arange(0.0, 30.0, 0.2), 21.0)
    for trace in range(TRACES):
        ours = occupancy_replay.occupied_at(rows, cells, trace, times)
        assert np.array_equal(ours, occupied_at(rows, cells, trace, times))


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    configs=st.integers(1, 40),
    within=st.sampled_from([0.0, 0.05, 0.19, 0.5]),
)
def test_distances_within_reach_are_those_to_every_cell(edo, seed, configs, within):
    """Cells that may come within reach get the exact distances; the others can only be far."""
    rng = np.random.default_rng(seed)
    start = rng.uniform(edo.lower, edo.upper)
    q = start + np.cumsum(rng.normal(0.0, 0.05, (configs, len(start))), axis=0)
    centres = rng.uniform([-0.2, -0.7, -0.1], [0.8, 0.7, 0.8], (150, 3))
    ours = prediction.cell_distances(edo, q, centres, within)
    theirs = all_cell_distances(edo, q, centres, within)
    kept = np.isfinite(ours).any(axis=0)
    assert ours[:, kept].tobytes() == theirs[:, kept].tobytes()
    assert np.all(theirs[:, ~kept] > within)


# the oracle: the replay and the distances as first written


def occupied_at(
    episodes: np.ndarray, cells: np.ndarray, trace: int, times: np.ndarray
) -> np.ndarray:
    """Boolean (len(times), len(cells)): which of ``cells`` trace ``trace`` occupies when."""
    column = {int(c): n for n, c in enumerate(cells)}
    out = np.zeros((len(times), len(cells)), dtype=bool)
    mine = episodes[(episodes[:, 1] == trace) & np.isin(episodes[:, 0], cells)]
    for cell, _, start, end in mine:
        out[:, column[int(cell)]] |= (times >= start - 1e-9) & (times < end - 1e-9)
    return out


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
) -> tuple[float, float, bool]:
    """One trace: (segment time, time at rest held by the operator, went around) [s]."""
    dt = reaction.control_step
    period = reaction.sensor_period
    last_tick = math.inf if horizon is None else horizon
    budget = int(10 * nominal / dt) + int(60.0 / dt)  # the run's own time bound
    ticks = np.arange(0.0, budget * dt + period, period)
    seen = occupied_at(episodes, cells, trace, np.minimum(ticks, last_tick))
    if not seen.any():
        return nominal, 0.0, False
    # runs of ticks that sense the same cells; per run, the distance at every path sample to
    # its nearest occupied cell
    changes = np.r_[0, np.nonzero(np.any(seen[1:] != seen[:-1], axis=1))[0] + 1]
    nearest = [
        (distances[:, row].min(axis=1) if row.any() else np.full(len(picks), np.inf)).tolist()
        for row in seen[changes]
    ]
    tick_rows = (np.searchsorted(changes, np.arange(len(seen)), side="right") - 1).tolist()
    rate_limits = limits.tolist()
    table = reaction.costs
    stop_cost = table.get("stop_and_go")
    around = [table[name] for name in DETOUR_CONTROLLERS if name in table]
    s = tau = at_rest = delay = 0.0
    sigma, blocked, clear_since, since = 1.0, False, -1.0, 0.0
    last_sample, last_tick_row = len(picks) - 1, len(tick_rows) - 1
    stop_at, resume_beyond = reaction.reaction, reaction.reaction + RESUME_HYSTERESIS
    per_sample, per_pick, per_tick = 1.0 / step, 1.0 / (step * EVERY), 1.0 / period
    end = nominal - 1e-9
    for _ in range(budget):
        if s >= end:
            return tau, at_rest, False
        here = int(s * per_sample + 0.5)
        sample = int(s * per_pick + 0.5)
        sample = sample if sample < last_sample else last_sample
        tick = int(tau * per_tick + 1e-9)
        d = nearest[tick_rows[tick if tick < last_tick_row else last_tick_row]][sample]
        if blocked and sigma <= 0.0 and d <= resume_beyond:
            # at rest and held until the next sensor sample: jump there (or to the switch)
            wait = _waiting(stop_cost, around, d, delay, tau - since, dt)
            n = max(1, math.ceil(((tick + 1) * period - tau) / dt - 1e-9))
            if wait is not None and wait < n:
                tau, at_rest = tau + wait * dt, at_rest + wait * dt
                return tau + (nominal - s) + reaction.detour_extra, at_rest, True
            if wait is not None or not around:
                tau, at_rest, delay = tau + n * dt, at_rest + n * dt, delay + n * dt
                continue
        if blocked and stop_cost is not None and around and tau - since >= SWITCH_DWELL:
            inverse = 0.0 if math.isinf(d) else 1.0 / max(d, MIN_DISTANCE)
            current = _cost(stop_cost, inverse, delay)
            best = min(_cost(c, inverse, delay) for c in around)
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
    return tau, at_rest, False


def all_cell_distances(
    robot: RobotModel, q: FloatArray, centres: np.ndarray, within: float = np.inf
) -> np.ndarray:
    """Distance [m] from the robot's surface at each configuration to each cell centre.

    Shape (len(q), len(centres)); the robot's shapes as capsules (others by their bounding
    sphere). Cells farther than ``within`` [m] from the box around the whole motion are +inf.
    """
    import pinocchio as pin

    shapes = prediction._moving_shapes(robot)
    if not len(centres) or not shapes:
        return np.full((len(q), len(centres)), np.inf)
    data = robot.model.createData()
    geometry_data = robot.collision_model.createData()
    frames = np.empty((len(q), len(shapes), 4, 4))  # each shape's placement per configuration
    placements = geometry_data.oMg
    for n, config in enumerate(q):
        pin.forwardKinematics(robot.model, data, config)
        pin.updateGeometryPlacements(robot.model, data, robot.collision_model, geometry_data)
        frames[n] = [placements[k].homogeneous for k, _, _ in shapes]
    halves = np.array([half for _, _, half in shapes])
    axis = frames[:, :, :3, 2] * halves[None, :, None]
    starts = frames[:, :, :3, 3] - axis
    ends = frames[:, :, :3, 3] + axis
    radii = np.array([r for _, r, _ in shapes])
    out = np.full((len(q), len(centres)), np.inf)
    points = np.concatenate([starts.reshape(-1, 3), ends.reshape(-1, 3)])
    reach = within + float(radii.max())
    close = np.all(
        (centres >= points.min(axis=0) - reach) & (centres <= points.max(axis=0) + reach), axis=1
    )
    if not close.any():
        return out
    centres = centres[close]
    best = np.full((len(q), len(centres)), np.inf)
    for m in range(len(shapes)):  # one shape at a time: small temporaries
        a, ab = starts[:, m], ends[:, m] - starts[:, m]  # (N, 3)
        length2 = np.maximum(np.einsum("ni,ni->n", ab, ab), 1e-12)
        ap = centres[None, :, :] - a[:, None, :]  # (N, V, 3)
        s = np.clip(np.einsum("nvi,ni->nv", ap, ab) / length2[:, None], 0.0, 1.0)
        gap = ap - s[..., None] * ab[:, None, :]
        np.minimum(best, np.sqrt(np.einsum("nvi,nvi->nv", gap, gap)) - radii[m], out=best)
    out[:, close] = best
    return out
