"""Reading occupancy files fast: libyaml, and the voxel rows and timelines ``hov build`` writes.

:func:`paci_cli.human.occupancy.load_volumes` tries this reader first; whatever it would not
judge as strictly as the strict loader (anchors, aliases, tags, duplicate keys, other forms)
it leaves to that loader, which locates every problem. ``tests/test_perf_hov_volumes.py``
holds the two readers to the same outcome.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np


class _Duplicate(Exception):
    """A mapping repeats a key."""


def fast_data(path: Path) -> Any:
    """The file's data read by libyaml, or None where the strict loader must decide."""
    import yaml

    base = getattr(yaml, "CSafeLoader", None)
    if base is None:
        return None
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeError):
        return None
    if any(mark in text for mark in ("&", "*", "<<", "!")):
        return None  # anchors, aliases, merge keys, tags

    class Unique(base):  # type: ignore[misc, valid-type]
        def construct_mapping(self, node: Any, deep: bool = False) -> Any:
            keys = [self.construct_object(key, deep=deep) for key, _ in node.value]
            if len({repr(k) for k in keys}) != len(keys):
                raise _Duplicate
            return super().construct_mapping(node, deep)

    blocks = _plain_blocks(text)
    try:
        data = yaml.load(text if blocks is None else blocks[0], Loader=Unique)
    except (yaml.YAMLError, _Duplicate, ValueError, RecursionError):
        return None
    if blocks is None:
        return data
    _, voxels, episodes = blocks
    if not isinstance(data, dict) or any(
        data.get(key) != [] for key, block in (("voxels", voxels), ("episodes", episodes)) if block
    ):
        return _yaml_data(text, Unique)
    if voxels:
        numbers = voxels.translate(_VOXEL_MARKS_TO_SPACES).split()
        data["voxels"] = np.array(list(map(float, numbers))).reshape(-1, 5).tolist()
    if episodes:
        data["episodes"] = [line[5:-1] for line in episodes.splitlines()]
    return data


def _yaml_data(text: str, loader: Any) -> Any:
    """``text`` read by ``loader`` (libyaml), or None where the strict loader must decide."""
    import yaml

    try:
        return yaml.load(text, Loader=loader)
    except (yaml.YAMLError, _Duplicate, ValueError, RecursionError):
        return None


_INTEGER = r"(?:0|[1-9][0-9]*)"
_DECIMAL = rf"{_INTEGER}(?:\.[0-9]+)?"
_VOXEL_BLOCK = re.compile(
    rf"^voxels:\n((?:  - \[{_INTEGER}, {_INTEGER}, {_INTEGER}, {_DECIMAL}, {_DECIMAL}\]\n)+)",
    re.MULTILINE,
)
_EPISODE_BLOCK = re.compile(r'^episodes:\n((?:  - "[0-9:.,\- ]*"\n)+)', re.MULTILINE)
_AFTER_BLOCK = re.compile(r"(?:#[^\n]*\n|\n)*(?:[A-Za-z]|\Z)")
_VOXEL_MARKS_TO_SPACES = str.maketrans("-[],", "    ")


def _plain_blocks(text: str) -> tuple[str, str, str] | None:
    """The file with ``[]`` for its voxel rows and timelines, and those, as ``hov build`` writes.

    None when neither is written so. A voxel row ``  - [I, J, K, P, D]`` of whole numbers and
    decimals (what YAML reads as ints and floats: ``float`` of the text is the number the
    model holds either way), a timeline ``  - "..."`` of digits, points, colons, commas,
    dashes and spaces (a double-quoted scalar without escapes: the text itself). Each block
    under its only top-level key, ended by the file or the next top-level key (comment lines
    between); the rest of the file, with ``[]`` for the blocks, is read by YAML as before.
    """
    reduced, found = text, []
    for key, pattern in (("voxels", _VOXEL_BLOCK), ("episodes", _EPISODE_BLOCK)):
        match = pattern.search(reduced)
        if match is None or len(re.findall(rf"^{key}\s*:", reduced, re.MULTILINE)) != 1:
            found.append("")
            continue
        if _AFTER_BLOCK.match(reduced, match.end()) is None:
            return None
        found.append(match.group(1))
        reduced = f"{reduced[: match.start()]}{key}: []\n{reduced[match.end() :]}"
    if not any(found):
        return None
    return reduced, found[0], found[1]


_NUMBER = r"[0-9]+(?:\.[0-9]+)?"
_SIMPLE_PART = rf"[0-9]+:{_NUMBER}-{_NUMBER}(?:,{_NUMBER}-{_NUMBER})*"
_SIMPLE_TIMELINE = re.compile(rf"(?:{_SIMPLE_PART}(?: {_SIMPLE_PART})*)?")
_SEPARATORS_ONLY = str.maketrans("", "", "0123456789.")
_SEPARATORS_TO_SPACES = str.maketrans(":-,|", "    ")


def plain_episodes(timelines: list[str]) -> np.ndarray | None:
    """:func:`_episodes` of timelines in the plain form ``paci hov build`` writes, all at once.

    ``TRACE:START-END,...`` parts one space apart, numbers of digits and one point: their rows
    are those :func:`parse_timeline` gives (each number read by ``float``). None when a
    timeline is in another form or an occupation is invalid (the one-at-a-time reader then
    says where).
    """
    if not all(map(_SIMPLE_TIMELINE.fullmatch, timelines)):
        return None
    joined = "|".join(t for t in timelines if t)  # number, separator, number, ... number
    if not joined:
        return np.zeros((0, 4))
    values = np.array(list(map(float, joined.translate(_SEPARATORS_TO_SPACES).split())))
    following = np.frombuffer(joined.translate(_SEPARATORS_ONLY).encode() + b"|", np.uint8)
    traces, starts = following == ord(":"), following == ord("-")
    ends = ~(traces | starts)
    start, end = values[starts], values[ends]
    if not (np.isfinite(start) & np.isfinite(end) & (start <= end)).all():
        return None
    trace = values[traces][np.cumsum(traces)[starts] - 1]  # the part each occupation is in
    cells = np.repeat(np.arange(len(timelines)), [t.count("-") for t in timelines])
    return np.column_stack([cells, trace, start, end]).astype(float)
