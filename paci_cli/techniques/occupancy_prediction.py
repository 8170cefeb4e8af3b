"""What the online module will do on a candidate path, replayed on the building traces.

A candidate's expected execution time is predicted by running, for every building trace, a
small model of the online module on that path: the robot follows the retimed trajectory; the
sensor sees, every sensor period, which occupancy cells the operator occupies (the episodes of
the occupancy file); stop and go stops the robot when an occupied cell comes within the
reaction distance t and resumes it beyond t + 2 cm for 0.2 s (``controllers/stop_and_go.py``);
the path rate changes within the joint acceleration limits (``run/follower.py``); each cycle
the behaviour's cost table is evaluated and, once a detour controller (reconnect, replan) is
cheaper by the switching margin, the robot goes around at the cost of a detour. Averaged over
the traces: nominal time, time stopped, time lost to detours (and slow-downs). Deterministic:
no random draw, bounded by the traces' length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from paci_cli.kin.robot import FloatArray, RobotModel

if TYPE_CHECKING:
    from paci_cli.behaviors.base import Cost
    from paci_cli.human.occupancy import Occupancy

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


class Prediction(NamedTuple):
    """A candidate's predicted execution, averaged over the building traces [s].

    ``stops``: time at rest, held by the operator; ``detours``: the rest of the delay
    (detours, stopping and restarting); ``interference``: fraction of the traces in which the
    robot stops; ``detour_probability``: fraction in which it goes around; ``swept``: the
    probability that the operator occupies the cells the path sweeps (within t) at some time
    of the segment; ``times``: the predicted time per trace; ``cells``: the swept cells.
    """

    nominal: float
    stops: float
    detours: float
    interference: float
    detour_probability: float
    swept: float
    times: tuple[float, ...]
    cells: tuple[int, ...] = ()

    @property
    def expected(self) -> float:
        """Nominal time plus the expected delay [s]."""
        return self.nominal + self.stops + self.detours


def _moving_shapes(robot: RobotModel) -> list[tuple[int, float, float]]:
    """(geometry index, radius, half length) of the robot's moving shapes, as capsules [m]."""
    shapes = []
    for k, (obj, info) in enumerate(
        zip(robot.collision_model.geometryObjects, robot.geometries, strict=True)
    ):
        if info.joint == 0:
            continue
        geometry = obj.geometry
        kind = type(geometry).__name__
        if kind in ("Capsule", "Cylinder"):
            shapes.append((k, float(geometry.radius), float(geometry.halfLength)))
        elif kind == "Sphere":
            shapes.append((k, float(geometry.radius), 0.0))
        else:
            geometry.computeLocalAABB()
            shapes.append((k, float(geometry.aabb_radius), 0.0))
    return shapes


def cell_distances(
    robot: RobotModel, q: FloatArray, centres: np.ndarray, within: float = np.inf
) -> np.ndarray:
    """Distance [m] from the robot's surface at each configuration to each cell centre.

    Shape (len(q), len(centres)); the robot's shapes as capsules (others by their bounding
    sphere). Cells farther than ``within`` [m] from the box around the whole motion are +inf.
    """
    import pinocchio as pin

    shapes = _moving_shapes(robot)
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


def _occupied_at(
    episodes: np.ndarray, cells: np.ndarray, trace: int, times: np.ndarray
) -> np.ndarray:
    """Boolean (len(times), len(cells)): which of ``cells`` trace ``trace`` occupies when."""
    column = {int(c): n for n, c in enumerate(cells)}
    out = np.zeros((len(times), len(cells)), dtype=bool)
    mine = episodes[(episodes[:, 1] == trace) & np.isin(episodes[:, 0], cells)]
    for cell, _, start, end in mine:
        out[:, column[int(cell)]] |= (times >= start - 1e-9) & (times < end - 1e-9)
    return out


def _rate_limits(trajectory_qd: FloatArray, acceleration_limits: FloatArray) -> np.ndarray:
    """Per sample, how fast the path rate may change [1/s] within the joint limits."""
    speed = np.abs(trajectory_qd)
    with np.errstate(divide="ignore"):
        ratio = np.where(speed > 1e-9, acceleration_limits[None, :] / speed, np.inf)
    limits: np.ndarray = np.minimum(ratio.min(axis=1), 1e3)
    return limits


def predict(
    robot: RobotModel,
    q: FloatArray,
    qd: FloatArray,
    step: float,
    occupancy: Occupancy,
    reaction: Reaction,
) -> Prediction:
    """Predict a candidate's execution (see the module docstring).

    Args:
        robot: the robot model.
        q: the candidate's trajectory samples [rad], every ``step`` [s].
        qd: their velocities [rad/s].
        step: the trajectory's sample step [s].
        occupancy: the volumes, with the building traces' episodes.
        reaction: what the online module does on this segment.
    """
    nominal = (len(q) - 1) * step
    picks = np.unique(np.r_[np.arange(0, len(q), EVERY), len(q) - 1])
    centres = occupancy.centers()
    reach = reaction.reaction + RESUME_HYSTERESIS + 0.05
    distances = cell_distances(robot, q[picks], centres, reach + reaction.margin) - reaction.margin
    near = distances.min(axis=0) if len(picks) and len(centres) else np.zeros(0)
    swept = np.nonzero(near <= reaction.reaction)[0]
    relevant = np.nonzero(near <= reach)[0]
    traces = max(occupancy.traces, 1)
    if not occupancy.timed:
        return _marginal(nominal, occupancy, swept, reaction)._replace(
            cells=tuple(int(c) for c in swept)
        )
    limits = _rate_limits(qd, robot.acceleration_limits * 0.999)
    times, stops, detours, stopped, went_around = [], [], [], 0, 0
    episodes = occupancy.episodes
    seen_swept = episodes[np.isin(episodes[:, 0], swept), 1]
    swept_hits = len(np.unique(seen_swept))
    mine = episodes[np.isin(episodes[:, 0], relevant)]
    for trace in range(traces):
        total, at_rest, around = _replay(
            mine,
            occupancy.horizon,
            relevant,
            distances[:, relevant],
            picks,
            limits,
            nominal,
            step,
            trace,
            reaction,
        )
        times.append(round(total, 4))
        stops.append(at_rest)
        detours.append(total - nominal - at_rest)
        stopped += int(at_rest > 0 or around)
        went_around += int(around)
    return Prediction(
        round(nominal, 4),
        round(float(np.mean(stops)), 4),
        round(float(np.mean(detours)), 4) + 0.0,
        round(stopped / traces, 6),
        round(went_around / traces, 6),
        round(swept_hits / traces, 6),
        tuple(times),
        tuple(int(c) for c in swept),
    )


def _marginal(
    nominal: float, occupancy: Occupancy, swept: np.ndarray, reaction: Reaction
) -> Prediction:
    """Without episodes (hand-written boxes): the likeliest swept cell's stay, once."""
    if not len(swept):
        return Prediction(round(nominal, 4), 0.0, 0.0, 0.0, 0.0, 0.0, ())
    p = occupancy.probability[swept]
    weights = p if p.sum() > 0 else np.ones(len(p))
    dwell = float(np.average(occupancy.dwell[swept], weights=weights))
    pi = float(np.max(p))
    return Prediction(
        round(nominal, 4),
        round(pi * (dwell + reaction.sensor_period), 4),
        round(pi * reaction.detour_extra, 4) if dwell > 3.0 else 0.0,
        round(pi, 6),
        0.0,
        round(pi, 6),
        (),
    )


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


def _replay(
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
    seen = _occupied_at(episodes, cells, trace, np.minimum(ticks, last_tick))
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
