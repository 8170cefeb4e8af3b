"""Canonical JSON of plan data: sorted keys, no spaces, Python's float text, fast.

The canonical text is exactly ``json.dumps(data, sort_keys=True, separators=(",", ":"))``:
the bytes a plan file holds and its ``content_sha256`` covers. Trajectories are most of a plan
(arrays of floats); they are written by orjson, whose float text differs from Python's
``repr`` in two ways only, both mended here: a value in [1e-5, 1e-4) is written without an
exponent (``0.0000443`` for ``4.43e-05``), and a one-digit negative exponent has no leading
zero (``1e-9`` for ``1e-09``). Everything else (keys, strings, their escapes) goes through
:mod:`json`, so the text does not depend on which writer produced which part.
"""

from __future__ import annotations

import itertools
import json
import re
from typing import Any

import orjson

_SENTINEL = "\x00paci-trajectory-{}\x00"
"""A stand-in string for a trajectory while the rest is serialised (task files hold no NUL)."""
_DELIMITERS = ",]}"
_STARTS = ("-", ",", "[", ":")
"""What stands before a number in orjson's text of a number array."""
_SHORT_EXPONENT = re.compile(r"e-(\d)(?=[,\]}])")


def dumps(data: Any) -> str:
    """The canonical JSON text of ``data`` (``json.dumps`` with sorted keys, no spaces)."""
    return json.dumps(data, sort_keys=True, separators=(",", ":"))


def _python_float_text(text: str) -> str | None:
    """Orjson's text of a number array with floats as ``repr`` writes them (None: unsure)."""
    if "0.0000" in text:  # orjson's 0.0000443 is repr's 4.43e-05
        pieces = text.split("0.0000")
        out = [pieces[0]]
        for before, piece in itertools.pairwise(pieces):
            if before[-1:] not in _STARTS:  # inside a longer number (10.00001)
                out += ["0.0000", piece]
                continue
            rest = piece.lstrip("0123456789")
            end = len(piece) - len(rest)
            if end == 0 or piece[0] == "0" or (rest and rest[0] not in _DELIMITERS):
                return None
            out += [piece[0], "." + piece[1:end] if end > 1 else "", "e-05", rest]
        text = "".join(out)
    if "e-" in text:  # orjson's 1e-9 is repr's 1e-09
        text = _SHORT_EXPONENT.sub(r"e-0\1", text)
    return text


def dumps_numbers(data: Any) -> str:
    """Canonical text of data made only of numbers, lists and dicts (a trajectory)."""
    try:
        raw = orjson.dumps(data, option=orjson.OPT_SORT_KEYS).decode()
    except orjson.JSONEncodeError:  # integers beyond 64 bits (a hand-made file), deep nesting
        return dumps(data)
    text = None if "null" in raw else _python_float_text(raw)  # orjson writes NaN as null
    return dumps(data) if text is None else text


def _without_trajectory(holder: Any, trajectories: list[Any]) -> Any:
    """``holder`` with its trajectory (when a dict) replaced by a stand-in, kept in order."""
    if not isinstance(holder, dict) or not isinstance(holder.get("trajectory"), dict):
        return holder
    trajectories.append(holder["trajectory"])
    return {**holder, "trajectory": _SENTINEL.format(len(trajectories) - 1)}


def _stand_in(data: dict[str, Any], trajectories: list[Any]) -> dict[str, Any]:
    segments = data.get("segments")
    if not isinstance(segments, list):
        return data
    out: list[Any] = []
    for segment in segments:
        segment = _without_trajectory(segment, trajectories)
        candidates = segment.get("candidates") if isinstance(segment, dict) else None
        if isinstance(candidates, list):
            segment = {
                **segment,
                "candidates": [_without_trajectory(c, trajectories) for c in candidates],
            }
        out.append(segment)
    return {**data, "segments": out}


def dumps_plan(data: dict[str, Any]) -> str:
    """Canonical text of plan data (the same as :func:`dumps`; ``data`` is not changed).

    Its trajectories are written by :func:`dumps_numbers`, the rest by :mod:`json`.
    """
    trajectories: list[Any] = []
    text = dumps(_stand_in(data, trajectories))
    tokens = [json.dumps(_SENTINEL.format(index)) for index in range(len(trajectories))]
    # sorted keys put a segment's candidates before its trajectory: splice by position
    places = sorted((text.find(token), index) for index, token in enumerate(tokens))
    if places and places[0][0] < 0:  # pragma: no cover - cannot happen: every stand-in is there
        return dumps(data)
    pieces: list[str] = []
    done = 0
    for at, index in places:
        pieces += [text[done:at], dumps_numbers(trajectories[index])]
        done = at + len(tokens[index])
    pieces.append(text[done:])
    return "".join(pieces)
