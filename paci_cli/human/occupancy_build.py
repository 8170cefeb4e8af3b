"""``paci hov build``: the voxel grid of recorded traces, and writing occupancy files.

Per voxel: the fraction of sampled time the operator occupies it, the mean length of its
occupations, and every occupation (episode) seen, which the planner replays to predict what the
online module will do (``techniques/occupancy_prediction.py``).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from paci_cli.errors import Diagnostic, UserError
from paci_cli.human.occupancy import MAX_BUILD_CELLS, MAX_BUILD_SAMPLES, WORKSPACE_RADIUS
from paci_cli.human.trace import HumanTrace

BRIDGE = 0.2
"""Occupations of one voxel closer than this [s] are joined (stop and go's resume dwell)."""


def _segment_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    denominator = float(ab @ ab)
    t = (
        np.zeros(len(points))
        if denominator < 1e-12
        else np.clip((points - a) @ ab / denominator, 0, 1)
    )
    distances: np.ndarray = np.linalg.norm(points - (a + t[:, None] * ab), axis=1)
    return distances


def _too_large(traces: list[HumanTrace], message: str, hint: str) -> UserError:
    names = [t.source for t in traces if t.source] or ["--human"]
    return UserError(message, [Diagnostic(names[0], 0, 0, "too-large", message, hint)])


def build_grid(
    traces: list[HumanTrace],
    voxel: float,
    thresholds: list[float],
    rate: float = 10.0,
    exclude: tuple[str, ...] = (),
    window: tuple[float, float] | None = None,
) -> dict[str, object]:
    """The voxel grid of the traces, as the data of an occupancy file.

    Per voxel: the fraction of sampled time it is occupied (over all traces together) and the
    mean length of its occupations [s]. A voxel is occupied at a sample when its centre lies
    inside a part's capsule. With ``window`` (start, end) [s] only samples in that time window
    of each trace count: the occupancy during the segment the volumes are for.
    """
    occupied: dict[tuple[int, int, int], list[int]] = {}
    samples_total = 0
    origin = np.array([-WORKSPACE_RADIUS] * 3)
    cells = math.floor(2 * WORKSPACE_RADIUS / voxel)
    runs: dict[tuple[int, int, int], list[float]] = {}
    plan: list[tuple[HumanTrace, int, int]] = []
    for trace in traces:
        first = 0 if window is None else max(0, math.ceil(window[0] * rate))
        last = math.floor(trace.duration * rate) if window is None else math.floor(window[1] * rate)
        plan.append((trace, first, max(0, last - first + 1)))
    if sum(steps for _, _, steps in plan) > MAX_BUILD_SAMPLES:
        raise _too_large(
            traces,
            f"{sum(s for _, _, s in plan)} samples (traces x duration x rate) exceed the "
            f"{MAX_BUILD_SAMPLES} one build takes",
            "lower --rate or give a --window",
        )
    work = 0
    offset = 0.0 if window is None else window[0]
    seen: list[tuple[tuple[int, int, int], int, float, float]] = []
    for number, (trace, first, steps) in enumerate(plan):
        tracks = {n: t.arrays() for n, t in trace.parts.items() if n not in exclude}
        last_on: dict[tuple[int, int, int], int] = {}
        start_on: dict[tuple[int, int, int], int] = {}
        for s in range(steps):
            t = (first + s) / rate
            current: set[tuple[int, int, int]] = set()
            for times, starts, ends, radii in tracks.values():
                i = int(np.searchsorted(times, t + 1e-9, side="right")) - 1
                if i < 0:
                    continue
                a, b, r = starts[i], ends[i], radii[i]
                lo = np.floor((np.minimum(a, b) - r - origin) / voxel)
                hi = np.floor((np.maximum(a, b) + r - origin) / voxel)
                lo, hi = (
                    np.clip(lo, 0, cells - 1).astype(int),
                    np.clip(hi, -1, cells - 1).astype(int),
                )
                if np.any(hi < lo):
                    continue  # the part is outside the workspace
                work += int(np.prod(hi - lo + 1))
                if work > MAX_BUILD_CELLS:
                    raise _too_large(
                        [trace],
                        f"the traces need more than {MAX_BUILD_CELLS} voxel tests",
                        "use a larger --voxel, a lower --rate or a --window",
                    )
                grid = np.stack(
                    np.meshgrid(
                        *(np.arange(a0, a1 + 1) for a0, a1 in zip(lo, hi, strict=True)),
                        indexing="ij",
                    ),
                    axis=-1,
                ).reshape(-1, 3)
                centres = origin + (grid + 0.5) * voxel
                keep = (_segment_distance(centres, a, b) <= r) & (
                    np.linalg.norm(centres, axis=1) <= WORKSPACE_RADIUS
                )
                inside = grid[keep]
                current.update(map(tuple, inside.tolist()))
            for key in current:
                occupied.setdefault(key, [0])[0] += 1
                if last_on.get(key) != s - 1:
                    start_on[key] = s
                last_on[key] = s
            for key, last in list(last_on.items()):
                if last == s - 1 and key not in current:
                    runs.setdefault(key, []).append((s - start_on[key]) / rate)
                    seen.append((key, number, (first + start_on[key]) / rate, (first + s) / rate))
                    del last_on[key]
        for key, last in last_on.items():
            runs.setdefault(key, []).append((last + 1 - start_on[key]) / rate)
            seen.append((key, number, (first + start_on[key]) / rate, (first + last + 1) / rate))
        samples_total += steps
    voxels: list[list[float]] = []
    row: dict[tuple[int, int, int], int] = {}
    for key in sorted(occupied):
        p = occupied[key][0] / samples_total
        dwell = float(np.mean(runs.get(key, [0.0])))
        row[key] = len(voxels)
        voxels.append([*key, round(p, 6), round(dwell, 3)])
    timelines = _timelines(seen, row, offset)
    return {
        "version": 1,
        "kind": "voxels",
        "voxel": voxel,
        "origin": origin.tolist(),
        "thresholds": sorted(thresholds),
        "samples": samples_total,
        "traces": len(traces),
        "window": list(window) if window is not None else None,
        "voxels": voxels,
        "episodes": timelines,
    }


def _timelines(
    seen: list[tuple[tuple[int, int, int], int, float, float]],
    row: dict[tuple[int, int, int], int],
    offset: float,
) -> list[str]:
    """Per voxel row, its occupations as ``"TRACE:START-END,..."`` from the window start [s].

    Occupations of a voxel less than :data:`BRIDGE` apart are joined: a gap that short never
    lets stop and go resume (it waits 0.2 s clear), and the edge of a trembling hand would
    otherwise flicker.
    """
    spans: dict[int, dict[int, list[list[float]]]] = {}
    for key, trace, start, end in sorted(seen, key=lambda e: (row[e[0]], e[1], e[2])):
        mine = spans.setdefault(row[key], {}).setdefault(trace, [])
        if mine and start - mine[-1][1] <= BRIDGE + 1e-9:
            mine[-1][1] = max(mine[-1][1], end)
        else:
            mine.append([start, end])
    return [
        " ".join(
            f"{trace}:"
            + ",".join(f"{round(a - offset, 3):g}-{round(b - offset, 3):g}" for a, b in runs)
            for trace, runs in sorted(spans.get(n, {}).items())
        )
        for n in range(len(row))
    ]


def write_grid(path: Path, grid: dict[str, object]) -> None:
    """Write an occupancy file atomically (flow-style voxel rows keep it compact)."""
    from paci_cli.io import atomic_write_text

    lines = [
        "# paci occupancy volumes (docs/hov.md): voxels [i, j, k, probability, mean dwell s]",
        f"version: {grid['version']}",
        f"kind: {grid['kind']}",
        f"voxel: {grid['voxel']}",
        f"origin: {grid['origin']}",
        f"thresholds: {grid['thresholds']}",
        f"samples: {grid['samples']}",
        f"traces: {grid['traces']}",
        "voxels:",
    ]
    voxels: list[list[float]] = grid["voxels"]  # type: ignore[assignment]
    lines += [f"  - [{int(v[0])}, {int(v[1])}, {int(v[2])}, {v[3]}, {v[4]}]" for v in voxels]
    if not voxels:
        lines[-1] = "voxels: []"
    episodes: list[str] = grid.get("episodes", [])  # type: ignore[assignment]
    if episodes:
        lines.append("# per voxel, in order: when each building trace occupied it")
        lines.append("# (TRACE:START-END,... [s] from the window start)")
        lines.append("episodes:")
        lines += [f'  - "{e}"' for e in episodes]
    if grid.get("window") is not None:
        lines.insert(8, f"window: {grid['window']}")
    atomic_write_text(path, "\n".join(lines) + "\n")
