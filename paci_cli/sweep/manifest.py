"""manifest.json: what a sweep folder was made with, so that ``--resume`` refuses another sweep.

Everything a results row depends on is recorded: the plan (by the sha256 of its file), the
segments, the grid, the repeats, the seed, the human (trace file by sha256, or the synthetic
obstruction), the sensor, the control rate, the emulated operator, the online planners'
settings, the columns and paci's version. ``--resume`` compares every field and reports each
difference at its line of the manifest. The file is written atomically before any execution
starts.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path
from typing import Any

from paci_cli import __version__
from paci_cli.errors import Diagnostic, UserError
from paci_cli.io import atomic_write_text
from paci_cli.sweep.execution import Scenario
from paci_cli.sweep.grid import Grid

MANIFEST = "manifest.json"
FORMAT = "paci-sweep"
VERSION = 1

_HINTS = {
    "plan": "the plan file changed since the sweep started",
    "human": "the trace file or the --obstruct settings changed",
}


def file_sha256(path: Path) -> str:
    """sha256 of a file's bytes."""
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def build(
    scenario: Scenario, grid: Grid, repeats: int, seed: int, columns: list[str]
) -> dict[str, Any]:
    """The manifest of a sweep (JSON data)."""
    human: dict[str, Any] | None = None
    if scenario.trace is not None:
        human = {"trace_sha256": file_sha256(Path(scenario.trace))}
    elif scenario.obstruction is not None:
        human = {"obstruction": dataclasses.asdict(scenario.obstruction)}
    data = {
        "format": FORMAT,
        "version": VERSION,
        "paci": __version__,
        "plan": {"sha256": file_sha256(Path(scenario.plan))},
        "segments": list(scenario.segments),
        "grid": [{"name": a.name, "values": list(a.values)} for a in grid.axes],
        "repeats": repeats,
        "seed": seed,
        "human": human,
        "sensor": scenario.sensor.settings(),
        "rate": scenario.rate,
        "confirm_after": scenario.confirm_after,
        "planning": _planning(scenario),
        "columns": columns,
    }
    if scenario.prediction is not None:  # absent without: earlier sweeps' manifests still match
        data["prediction"] = dataclasses.asdict(scenario.prediction)
    return data


def _planning(scenario: Scenario) -> dict[str, Any]:
    return {
        "budget": scenario.planning_budget if scenario.planning_budget is not None else "plan",
        "latency": scenario.planning_latency if scenario.planning_latency is not None else "model",
    }


def _text(data: dict[str, Any]) -> str:
    return json.dumps(data, indent=2, sort_keys=True) + "\n"


def write(folder: Path, data: dict[str, Any]) -> Path:
    """Write ``folder/manifest.json`` atomically."""
    path = folder / MANIFEST
    atomic_write_text(path, _text(data))
    return path


def _line_of(text: str, key: str) -> int:
    needle = f'\n  "{key}":'
    index = text.find(needle)
    return text.count("\n", 0, index) + 2 if index >= 0 else 1


def _show(value: Any) -> str:
    text = json.dumps(value, sort_keys=True)
    return text if len(text) <= 80 else text[:77] + "..."


def check(folder: Path, data: dict[str, Any]) -> None:
    """Refuse to resume ``folder`` unless its manifest equals ``data``.

    Raises:
        UserError: no manifest beside an existing results.csv, an unreadable one, or one that
            differs (one diagnostic per differing field, at its line).
    """
    path = folder / MANIFEST
    name = str(path)
    hint = "use another --out, or drop --resume to start this sweep afresh"
    if not path.exists():
        if (folder / "results.csv").exists():
            message = "results.csv has no manifest.json beside it: it cannot be matched"
            raise UserError(message, [Diagnostic(name, 0, 0, "sweep-resume", message, hint)])
        return
    try:
        text = path.read_text(encoding="utf-8")
        stored = json.loads(text)
        if not isinstance(stored, dict) or stored.get("format") != FORMAT:
            raise ValueError("not a paci sweep manifest")
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        line = getattr(exc, "lineno", 0)
        col = getattr(exc, "colno", 0)
        message = f"unreadable manifest: {exc}"
        raise UserError(
            message, [Diagnostic(name, line, col, "sweep-resume", message, hint)]
        ) from None
    problems = []
    for key in sorted(set(stored) | set(data)):
        if stored.get(key) != data.get(key):
            message = (
                f"this folder was made with {key} = {_show(stored.get(key))}; "
                f"this sweep has {_show(data.get(key))}"
            )
            problems.append(
                Diagnostic(
                    name, _line_of(text, key), 3, "sweep-resume", message, _HINTS.get(key, hint)
                )
            )
    if problems:
        raise UserError(f"{folder} was made by another sweep", problems)
