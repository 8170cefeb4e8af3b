"""Human occupancy volumes (after Pellegrinelli et al., CIRP Annals 65(1), 2016).

An occupancy file (YAML, ``docs/hov.md``) is a voxel grid — each occupied voxel with the
probability that the operator occupies it during the task and the mean time an occupation lasts
— or a list of boxes with the same two numbers. Thresholds group the voxels into human
occupancy volumes (HOVs): volume k holds the voxels whose probability is at least threshold k.
``paci hov build`` makes the grid from recorded traces.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, ValidationError, field_validator

from paci_cli.errors import Diagnostic, UserError
from paci_cli.formats.common import StrictModel
from paci_cli.human.trace import HumanTrace

Probability = Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False)]
Seconds = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
Coordinate = Annotated[float, Field(ge=-100.0, le=100.0, allow_inf_nan=False)]
"""A position in the robot base frame [m] (a cell is metres across, never kilometres)."""
WORKSPACE_RADIUS = 2.0
"""Occupancy farther than this from the robot base [m] is outside any cell paci plans in."""
MAX_BUILD_CELLS = 20_000_000
"""Most voxel tests one ``hov build`` may make (sum over samples and parts): its work bound."""
MAX_BUILD_SAMPLES = 1_000_000
"""Most trace samples one ``hov build`` may take (traces x duration x rate)."""
MAX_VOXELS = 2_000_000
"""Most voxels a grid file may list."""


class VolumeFileError(UserError):
    """An occupancy file has problems; ``diagnostics`` lists them."""


class Box(StrictModel):
    """An axis-aligned box [m] with its occupancy probability and mean dwell [s]."""

    min: Annotated[list[Coordinate], Field(min_length=3, max_length=3)]
    max: Annotated[list[Coordinate], Field(min_length=3, max_length=3)]
    probability: Probability
    dwell: Seconds = 0.0


class VoxelGrid(StrictModel):
    """Voxels of edge ``voxel`` [m] from ``origin`` (the min corner of voxel 0, 0, 0).

    ``voxels`` lists the occupied ones as [i, j, k, probability, mean dwell s].
    """

    version: Literal[1]
    kind: Literal["voxels"]
    voxel: Annotated[float, Field(gt=0.0, le=1.0, allow_inf_nan=False)]
    origin: Annotated[list[Coordinate], Field(min_length=3, max_length=3)]
    thresholds: Annotated[list[Probability], Field(min_length=1)]
    voxels: Annotated[
        list[Annotated[list[float], Field(min_length=5, max_length=5)]],
        Field(max_length=MAX_VOXELS),
    ]
    samples: int = 0
    traces: int = 0
    window: Annotated[list[float], Field(min_length=2, max_length=2)] | None = None
    """The time window [s] of the traces the grid was built from, if not the whole traces."""

    @field_validator("voxels")
    @classmethod
    def _valid_entries(cls, voxels: list[list[float]]) -> list[list[float]]:
        for entry in voxels:
            i, j, k, p, d = entry
            if min(i, j, k) < 0 or any(not float(v).is_integer() for v in (i, j, k)):
                raise ValueError(f"voxel indices must be whole numbers >= 0, got {entry[:3]}")
            if not 0.0 <= p <= 1.0 or not math.isfinite(p):
                raise ValueError(f"probability {p} of voxel {entry[:3]} is outside [0, 1]")
            if d < 0 or not math.isfinite(d):
                raise ValueError(f"dwell {d} s of voxel {entry[:3]} must be >= 0")
        return voxels


class BoxList(StrictModel):
    """Occupancy as boxes."""

    version: Literal[1]
    kind: Literal["boxes"]
    thresholds: Annotated[list[Probability], Field(min_length=1)]
    boxes: list[Box]


VolumeFile = Annotated[VoxelGrid | BoxList, Field(discriminator="kind")]


class Occupancy:
    """Occupancy as boxes (a voxel is a box) with probabilities and dwells, plus thresholds."""

    def __init__(
        self,
        lows: np.ndarray,
        highs: np.ndarray,
        probability: np.ndarray,
        dwell: np.ndarray,
        thresholds: list[float],
    ) -> None:
        self.lows, self.highs = lows, highs
        self.probability, self.dwell = probability, dwell
        self.thresholds = sorted(thresholds)

    @property
    def count(self) -> int:
        """Number of occupied cells."""
        return len(self.probability)

    def above(self, threshold: float) -> np.ndarray:
        """Indices of the cells whose probability is at least ``threshold``."""
        return np.nonzero(self.probability >= threshold)[0]

    def centers(self) -> np.ndarray:
        """Cell centres [m]."""
        centres: np.ndarray = (self.lows + self.highs) / 2.0
        return centres


def load_volumes(path: Path, display: str | None = None) -> Occupancy:
    """Read and validate an occupancy file (located errors, like task files).

    Raises:
        VolumeFileError: with every problem found.
    """
    from pydantic import TypeAdapter

    from paci_cli.formats.diagnose import diagnostics_from_validation
    from paci_cli.formats.yaml_loader import YamlLoadError, load_yaml_file

    name = display if display is not None else str(path)
    try:
        data = load_yaml_file(path, name)
    except YamlLoadError as exc:
        raise VolumeFileError(f"{name}: invalid YAML", exc.diagnostics) from None
    if not isinstance(data, dict):
        raise VolumeFileError(
            name, [Diagnostic(name, 1, 1, "not-a-mapping", "an occupancy file is a mapping")]
        )
    chosen: dict[object, type[VoxelGrid] | type[BoxList]] = {"voxels": VoxelGrid, "boxes": BoxList}
    kind = data.get("kind")
    try:
        # the model of its kind directly: errors then locate without the union's tag in between
        model = (
            chosen[kind].model_validate(data)
            if isinstance(kind, str) and kind in chosen
            else TypeAdapter(VolumeFile).validate_python(data)
        )
    except ValidationError as exc:
        from pydantic import BaseModel

        root: type[BaseModel] = BoxList if data.get("kind") == "boxes" else VoxelGrid
        raise VolumeFileError(name, diagnostics_from_validation(exc, data, name, root)) from None
    if isinstance(model, VoxelGrid):
        entries = np.array(model.voxels, dtype=float).reshape(-1, 5)
        lows = np.array(model.origin) + entries[:, :3] * model.voxel
        highs = lows + model.voxel
        occupancy = Occupancy(lows, highs, entries[:, 3], entries[:, 4], model.thresholds)
    else:
        lows = np.array([b.min for b in model.boxes]).reshape(-1, 3)
        highs = np.array([b.max for b in model.boxes]).reshape(-1, 3)
        bad = np.nonzero(np.any(highs <= lows, axis=1))[0]
        if len(bad):
            from paci_cli.formats.diagnose import locate

            mark = locate(data, ("boxes", int(bad[0]), "max")).mark
            raise VolumeFileError(
                name,
                [
                    Diagnostic(
                        name,
                        mark.line if mark else 1,
                        mark.col if mark else 1,
                        "value",
                        f"boxes[{bad[0]}]: max must exceed min on every axis",
                    )
                ],
            )
        occupancy = Occupancy(
            lows,
            highs,
            np.array([b.probability for b in model.boxes]),
            np.array([b.dwell for b in model.boxes]),
            model.thresholds,
        )
    far = (
        np.linalg.norm(occupancy.centers(), axis=1) > WORKSPACE_RADIUS
        if occupancy.count
        else np.zeros(0, bool)
    )
    if far.any():
        raise VolumeFileError(
            name,
            [
                Diagnostic(
                    name,
                    1,
                    1,
                    "value",
                    f"{int(far.sum())} occupied cell(s) lie more than {WORKSPACE_RADIUS} m "
                    "from the robot base: outside its workspace",
                    "the grid is in the robot base frame",
                )
            ],
        )
    return occupancy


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
    for trace, first, steps in plan:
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
                    del last_on[key]
        for key, last in last_on.items():
            runs.setdefault(key, []).append((last + 1 - start_on[key]) / rate)
        samples_total += steps
    voxels = []
    for key in sorted(occupied):
        p = occupied[key][0] / samples_total
        dwell = float(np.mean(runs.get(key, [0.0])))
        voxels.append([*key, round(p, 6), round(dwell, 3)])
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
    }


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
    if grid.get("window") is not None:
        lines.insert(8, f"window: {grid['window']}")
    atomic_write_text(path, "\n".join(lines) + "\n")
