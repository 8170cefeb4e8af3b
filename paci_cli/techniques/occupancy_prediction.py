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
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.techniques.occupancy_replay import EVERY as EVERY
from paci_cli.techniques.occupancy_replay import RESUME_HYSTERESIS as RESUME_HYSTERESIS
from paci_cli.techniques.occupancy_replay import NearestCells, replay
from paci_cli.techniques.occupancy_replay import Reaction as Reaction

if TYPE_CHECKING:
    from paci_cli.human.occupancy import Occupancy

BOUND_RUN = 8
"""Cells far from the motion are found from boxes around each shape over this many samples."""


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
    sphere). Cells farther than ``within`` [m] from the robot at every configuration may be
    +inf (those seen far from boxes around the shapes' motion are; the others are exact).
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
    if close.any() and math.isfinite(within):
        close[close] = _may_come_within(starts, ends, radii, centres[close], within)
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


def _may_come_within(
    starts: np.ndarray, ends: np.ndarray, radii: np.ndarray, centres: np.ndarray, within: float
) -> np.ndarray:
    """Per centre: False where it is farther than ``within`` [m] from every shape at every sample.

    A lower bound of the distance: from the centre to the box around each shape's axis over a
    run of :data:`BOUND_RUN` samples, less the shape's radius (with a micrometre of slack, so
    that rounding never drops a cell the exact distance would keep).
    """
    lows, highs = np.minimum(starts, ends), np.maximum(starts, ends)  # (N, M, 3)
    runs = np.arange(0, len(starts), BOUND_RUN)
    lows = np.minimum.reduceat(lows, runs, axis=0)  # (R, M, 3)
    highs = np.maximum.reduceat(highs, runs, axis=0)
    c = centres[:, None, None, :]  # (V, 1, 1, 3)
    gap = np.maximum(np.maximum(lows - c, c - highs), 0.0)  # (V, R, M, 3)
    bound = np.sqrt(np.einsum("vrmi,vrmi->vrm", gap, gap)) - radii
    keep: np.ndarray = bound.min(axis=(1, 2)) <= within + 1e-6
    return keep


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
    nearest = NearestCells(distances[:, relevant])
    for trace in range(traces):
        total, at_rest, around = replay(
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
            nearest,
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
