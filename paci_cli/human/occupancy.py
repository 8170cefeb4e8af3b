"""Human occupancy volumes (after Pellegrinelli et al., CIRP Annals 65(1), 2016).

An occupancy file (YAML, ``docs/hov.md``) is a voxel grid — each occupied voxel with the
probability that the operator occupies it during the task and the mean time an occupation lasts
— or a list of boxes with the same two numbers. Thresholds group the voxels into human
occupancy volumes (HOVs): volume k holds the voxels whose probability is at least threshold k.
``paci hov build`` makes the grid from recorded traces (:mod:`paci_cli.human.occupancy_build`).
"""

from __future__ import annotations

import functools
import math
import re
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import AfterValidator, Field, ValidationError, field_validator

from paci_cli.errors import Diagnostic, UserError
from paci_cli.formats.common import StrictModel
from paci_cli.human.occupancy_read import fast_data, plain_episodes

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


_SPAN = re.compile(r"(\d+):([^\s]+)")


def parse_timeline(text: str) -> list[tuple[int, float, float]]:
    """The occupations in one cell's timeline: ``"TRACE:START-END,START-END TRACE:..."`` [s].

    Raises:
        ValueError: the text is not such a timeline, or an occupation ends before it starts.
    """
    return list(_parse_timeline(text))


@functools.lru_cache(maxsize=65536)
def _parse_timeline(text: str) -> tuple[tuple[int, float, float], ...]:
    """:func:`parse_timeline`, remembered while one file loads (validated, then used)."""
    out: list[tuple[int, float, float]] = []
    for part in text.split():
        match = _SPAN.fullmatch(part)
        if match is None:
            raise ValueError(f"{part!r} is not TRACE:START-END[,START-END...]")
        trace = int(match.group(1))
        for span in match.group(2).split(","):
            start_s, sep, end_s = span.rpartition("-")
            try:
                start, end = float(start_s), float(end_s)
            except ValueError:
                raise ValueError(f"{span!r} in {part!r} is not START-END [s]") from None
            if not sep or not (math.isfinite(start) and math.isfinite(end) and start <= end):
                raise ValueError(f"{span!r} in {part!r}: START-END [s], finite, START <= END")
            out.append((trace, start, end))
    return tuple(out)


def _valid_timeline(text: str) -> str:
    parse_timeline(text)
    return text


Timeline = Annotated[str, AfterValidator(_valid_timeline)]
"""When the building traces occupied one cell (see :func:`parse_timeline`)."""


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
    episodes: Annotated[list[Timeline], Field(default_factory=list, max_length=MAX_VOXELS)]
    """Per voxel (same order), when the building traces occupied it, from the window start."""

    @field_validator("voxels")
    @classmethod
    def _valid_entries(cls, voxels: list[list[float]]) -> list[list[float]]:
        entries = np.array(voxels, dtype=float).reshape(-1, 5)
        with np.errstate(invalid="ignore"):
            index = entries[:, :3]
            bad = (index < 0).any(axis=1) | ~(np.isfinite(index) & (index == np.floor(index))).all(
                axis=1
            )
            p, d = entries[:, 3], entries[:, 4]
            bad |= ~((p >= 0.0) & (p <= 1.0) & np.isfinite(p)) | ~((d >= 0) & np.isfinite(d))
        for n in np.nonzero(bad)[0][:1].tolist():  # the first bad entry, said as before
            entry = voxels[n]
            i, j, k, p_n, d_n = entry
            if min(i, j, k) < 0 or any(not float(v).is_integer() for v in (i, j, k)):
                raise ValueError(f"voxel indices must be whole numbers >= 0, got {entry[:3]}")
            if not 0.0 <= p_n <= 1.0 or not math.isfinite(p_n):
                raise ValueError(f"probability {p_n} of voxel {entry[:3]} is outside [0, 1]")
            raise ValueError(f"dwell {d_n} s of voxel {entry[:3]} must be >= 0")
        return voxels


class BoxList(StrictModel):
    """Occupancy as boxes."""

    version: Literal[1]
    kind: Literal["boxes"]
    thresholds: Annotated[list[Probability], Field(min_length=1)]
    boxes: list[Box]
    traces: int = 0
    episodes: Annotated[list[Timeline], Field(default_factory=list, max_length=MAX_VOXELS)]
    """Per box (same order), when the building traces occupied it, from the segment's start."""


VolumeFile = Annotated[VoxelGrid | BoxList, Field(discriminator="kind")]


class _FastVoxelGrid(VoxelGrid):
    """:class:`VoxelGrid` whose timelines are read together (the fast reader's model)."""

    episodes: Annotated[list[str], Field(default_factory=list, max_length=MAX_VOXELS)]


class _FastBoxList(BoxList):
    """:class:`BoxList` whose timelines are read together (the fast reader's model)."""

    episodes: Annotated[list[str], Field(default_factory=list, max_length=MAX_VOXELS)]


class Occupancy:
    """Occupancy as boxes (a voxel is a box) with probabilities and dwells, plus thresholds."""

    def __init__(
        self,
        lows: np.ndarray,
        highs: np.ndarray,
        probability: np.ndarray,
        dwell: np.ndarray,
        thresholds: list[float],
        episodes: np.ndarray | None = None,
        traces: int = 0,
        horizon: float | None = None,
        voxel: float | None = None,
        timed: bool = False,
    ) -> None:
        self.lows, self.highs = lows, highs
        self.probability, self.dwell = probability, dwell
        self.thresholds = sorted(thresholds)
        self.episodes = np.zeros((0, 4)) if episodes is None else episodes.reshape(-1, 4)
        """Occupations seen in the building traces: cell, trace, start [s], end [s]."""
        self.traces = traces
        """Number of building traces (the episodes' trace indices are below it)."""
        self.horizon = horizon
        """Length of the time window the grid covers [s] (None: the whole traces)."""
        self.voxel = voxel
        """Edge of the cells when they are the voxels of a grid [m]."""
        self.timed = timed
        """Whether the file lists when the building traces occupied each cell."""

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

    A well-formed file is read with libyaml (grids are large); anything the fast reader
    would not reject as the strict loader does (anchors, aliases, duplicate keys) and every
    invalid file go through the strict loader, which locates each problem.

    Raises:
        VolumeFileError: with every problem found.
    """
    from paci_cli.formats.yaml_loader import YamlLoadError, load_yaml_file

    _parse_timeline.cache_clear()  # shared by this file's validation and use only

    name = display if display is not None else str(path)
    fast = fast_data(path)
    if fast is not None:
        try:
            return _from_data(fast, name, fast=True)
        except VolumeFileError:
            pass  # the strict loader says where
    try:
        data = load_yaml_file(path, name)
    except YamlLoadError as exc:
        raise VolumeFileError(f"{name}: invalid YAML", exc.diagnostics) from None
    return _from_data(data, name)


def _from_data(data: Any, name: str, fast: bool = False) -> Occupancy:
    """Validate loaded data into occupancy (see :func:`load_volumes`).

    ``fast``: the timelines are read all at once in the form ``paci hov build`` writes; any
    other form, or any problem, raises without locating it (the strict loader then does).
    """
    from pydantic import TypeAdapter

    from paci_cli.formats.diagnose import diagnostics_from_validation

    if not isinstance(data, dict):
        raise VolumeFileError(
            name, [Diagnostic(name, 1, 1, "not-a-mapping", "an occupancy file is a mapping")]
        )
    chosen: dict[object, type[VoxelGrid] | type[BoxList]] = (
        {"voxels": _FastVoxelGrid, "boxes": _FastBoxList}
        if fast
        else {"voxels": VoxelGrid, "boxes": BoxList}
    )
    kind = data.get("kind")
    if fast and not (isinstance(kind, str) and kind in chosen):
        raise VolumeFileError(name, [])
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
    episodes = plain_episodes(model.episodes) if fast else _episodes(model.episodes)
    if episodes is None:
        raise VolumeFileError(name, [])
    if isinstance(model, VoxelGrid):
        entries = np.array(model.voxels, dtype=float).reshape(-1, 5)
        lows = np.array(model.origin) + entries[:, :3] * model.voxel
        highs = lows + model.voxel
        window = model.window
        occupancy = Occupancy(
            lows,
            highs,
            entries[:, 3],
            entries[:, 4],
            model.thresholds,
            episodes,
            model.traces,
            None if window is None else window[1] - window[0],
            model.voxel,
            bool(model.episodes),
        )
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
            episodes,
            model.traces,
            timed=bool(model.episodes),
        )
    problem = _episode_out_of_range(occupancy, len(model.episodes))
    if problem is not None:
        from paci_cli.formats.diagnose import locate

        mark = locate(data, ("episodes",), key_mark=True).mark
        raise VolumeFileError(
            name,
            [
                Diagnostic(
                    name,
                    mark.line if mark else 1,
                    mark.col if mark else 1,
                    "value",
                    f"episodes: {problem}",
                    "rebuild the file with paci hov build",
                )
            ],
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


def _episodes(timelines: list[str]) -> np.ndarray:
    """The timelines as rows (cell, trace, start [s], end [s])."""
    rows = [(cell, *span) for cell, text in enumerate(timelines) for span in parse_timeline(text)]
    return np.array(rows, dtype=float).reshape(-1, 4)


def _episode_out_of_range(occupancy: Occupancy, listed: int) -> str | None:
    """What is wrong with the episodes' cells or traces, if anything."""
    if listed and listed != occupancy.count:
        return f"{listed} timelines for {occupancy.count} cells: one per cell, in their order"
    episodes = occupancy.episodes
    if len(episodes) and int(episodes[:, 1].max()) >= occupancy.traces:
        return f"a timeline names trace {int(episodes[:, 1].max())}, but traces: {occupancy.traces}"
    return None
