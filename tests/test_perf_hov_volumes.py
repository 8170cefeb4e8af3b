"""Occupancy files read fast give what the strict loader gives: the same cells and timelines,
and for any file it would judge otherwise, its own located errors."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.formats.yaml_loader import YamlLoadError, load_yaml_file
from paci_cli.human import occupancy
from paci_cli.human.occupancy import VolumeFileError, load_volumes
from paci_cli.human.occupancy_build import write_grid
from tests.conftest import EXAMPLES

FIELDS = ("lows", "highs", "probability", "dwell", "episodes")


def _outcome(read):
    """What reading gives: the occupancy's numbers, or the problems found."""
    try:
        got = read()
    except VolumeFileError as exc:
        return ("problems", [repr(d) for d in exc.diagnostics])
    arrays = tuple(getattr(got, f).tobytes() for f in FIELDS)
    return ("occupancy", arrays, got.thresholds, got.traces, got.horizon, got.voxel, got.timed)


def _strict(path):
    """The oracle: the strict loader (located YAML) and the models' one-at-a-time checks."""

    def read():
        try:
            data = load_yaml_file(path, str(path))
        except YamlLoadError as exc:
            raise VolumeFileError("invalid YAML", exc.diagnostics) from None
        return occupancy._from_data(data, str(path))

    return _outcome(read)


def _same_as_strict(path):
    fast = _outcome(lambda: load_volumes(path, str(path)))
    assert fast == _strict(path)
    return fast


def _grid(seed: int, cells: int, traces: int) -> dict[str, object]:
    rng = np.random.default_rng(seed)
    voxels = [
        [
            int(rng.integers(45, 56)),
            int(rng.integers(45, 56)),
            int(rng.integers(45, 56)),
            float(rng.choice([0.0, 1.0, round(float(rng.uniform()), 4), 5e-05])),
            round(float(rng.exponential(2.0)), 3),
        ]
        for _ in range(cells)
    ]
    episodes = []
    for _ in range(cells):
        parts = []
        for trace in sorted(set(rng.integers(0, traces, int(rng.integers(0, 3))).tolist())):
            starts = np.sort(np.round(rng.uniform(0.0, 20.0, int(rng.integers(1, 4))), 2))
            spans = [f"{a:g}-{a + round(float(rng.uniform(0, 3)), 2):g}" for a in starts]
            parts.append(f"{trace}:{','.join(spans)}")
        episodes.append(" ".join(parts))
    return {
        "version": 1,
        "kind": "voxels",
        "voxel": 0.04,
        "origin": [-2.0, -2.0, -2.0],
        "thresholds": [0.1, 0.5],
        "samples": 100,
        "traces": traces,
        "window": [1.5, 21.5] if seed % 2 else None,
        "voxels": voxels,
        "episodes": episodes,
    }


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), cells=st.integers(0, 40), traces=st.integers(1, 5))
def test_built_files_read_as_the_strict_loader_reads_them(tmp_path_factory, seed, cells, traces):
    path = tmp_path_factory.mktemp("grid") / "volumes.yaml"
    write_grid(path, _grid(seed, cells, traces))
    _same_as_strict(path)


EDITS = [
    ("  - [", "  -  ["),  # other spacing
    (", 0.", ", 00."),  # not a plain decimal
    ("]\n", "]  # a comment\n"),
    ("]\n", "]\n\n"),
    ("episodes:\n", "# a comment\nepisodes:\n"),
    ('"\n', '"\n# between\n'),
    ('  - "', '  - "\\x41'),  # an escape
    ('  - "', '  - "9'),  # another trace
    ("-", "--"),
    ("\nvoxels:", "\nvoxels: []\nvoxels:"),  # a duplicate key
    ("\nepisodes:", '\n"episodes": []\nepisodes:'),
    ("version: 1\n", "version: 1\nwhy: |\n  voxels:\n"),
    ("traces: ", "traces: -"),
    (", 0.0", ", 1.5"),  # a probability out of range
    ("[4", "[-4"),
    ("0.", "0.5e-3"),
    ("\n", "\r\n"),
    ("kind: voxels", "kind: [voxels]"),  # not a name at all
    ("kind: voxels", "kind: {voxels: 1}"),
    ("kind: voxels", "kind: boxes"),
]


@settings(max_examples=120, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    edit=st.sampled_from(EDITS),
    which=st.integers(0, 50),
)
def test_edited_files_are_judged_as_the_strict_loader_judges_them(
    tmp_path_factory, seed, edit, which
):
    """Good or bad, anything but the plain form gives the strict loader's outcome."""
    text = (EXAMPLES / "hov" / "volumes.yaml").read_text()
    if seed % 3:
        path = tmp_path_factory.mktemp("grid") / "built.yaml"
        write_grid(path, _grid(seed, 12, 3))
        text = path.read_text()
    old, new = edit
    places = [n for n in range(len(text)) if text.startswith(old, n)]
    if places:
        n = places[which % len(places)]
        text = text[:n] + new + text[n + len(old) :]
    path = tmp_path_factory.mktemp("edited") / "volumes.yaml"
    path.write_bytes(text.encode())
    _same_as_strict(path)


def test_the_example_reads_as_the_strict_loader_reads_it():
    kind, *_ = _same_as_strict(EXAMPLES / "hov" / "volumes.yaml")
    assert kind == "occupancy"
