"""Guided authoring (paper §4, GUI): a task built segment by segment, each checked at once.

``new_task`` asks for the robot, the scene, named locations and the segments (technique, the
fields it needs, a compatible behaviour, cost overrides); every location is checked by IK and
every segment by ``paci validate`` as soon as it is entered. ``edit_task`` lists, adds,
modifies, deletes and moves segments and locations; a derived task (``--as``) keeps only what
differs from the original and ``extends`` it.
"""

from __future__ import annotations

import copy
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import yaml

from paci_cli.authoring.questions import Asker
from paci_cli.behaviors import BEHAVIORS
from paci_cli.spec.planners import PLANNERS

TECHNIQUES = ["user_defined", "relevant_trajectory", "tool_operation", "human_occupancy_volumes"]
MOTION_BEHAVIORS = [k for k in BEHAVIORS.kinds() if k != "human_contact"]
DEFAULT_TABLE = {
    "name": "table",
    "kind": "box",
    "size": [1.2, 1.0, 0.04],
    "pose": {"xyz": [0.25, 0, -0.02]},
}


def _numbers(count: int) -> Any:
    def check(answer: str) -> str | None:
        parts = answer.replace(",", " ").split()
        try:
            values = [float(p) for p in parts]
        except ValueError:
            return f"give {count} numbers separated by spaces"
        if len(values) != count or not all(math.isfinite(v) for v in values):
            return f"give {count} numbers separated by spaces"
        return None

    return check


def _vector(text: str) -> list[float]:
    return [float(p) for p in text.replace(",", " ").split()]


def _number(low: float, high: float) -> Any:
    def check(answer: str) -> str | None:
        try:
            value = float(answer)
        except ValueError:
            return "a number"
        return None if low < value <= high else f"a number in ({low:g}, {high:g}]"

    return check


class Wizard:
    """The questions of a task, asked through an :class:`Asker`; ``data`` is the task so far."""

    def __init__(
        self, asker: Asker, data: dict[str, Any], folder: Path, plan: bool = False
    ) -> None:
        self.asker = asker
        self.data = data
        self.folder = folder
        self.plan = plan
        self._warned: set[str] = set()

    @property
    def deg(self) -> bool:
        """Angles in degrees."""
        return bool(self.data.get("units", {}).get("angles") == "deg")

    # -- checks --------------------------------------------------------------------------
    def problems(self, data: dict[str, Any], plan: bool = False) -> list[str]:
        """What ``paci validate`` (and, with ``plan``, ``paci compile``) says of ``data``.

        ``data`` is written to a temporary file beside the task, so relative paths resolve.
        """
        from paci_cli.api import compile_task, validate_task_file
        from paci_cli.errors import UserError

        fd, name = tempfile.mkstemp(suffix=".yaml", dir=self.folder, prefix=".paci-new-")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as handle:
                handle.write(dump_task(data))
            report = validate_task_file(Path(name), "the task")
            diagnostics = [d for d in report.diagnostics if d.severity == "error"]
            for warning in report.diagnostics:
                if warning.severity == "warning" and warning.message not in self._warned:
                    self._warned.add(warning.message)
                    self.asker.say(f"warning: {warning.message}")
            if plan and report.ok:
                try:
                    compile_task(Path(name), display="the task")
                except UserError as exc:
                    diagnostics += exc.diagnostics
        finally:
            Path(name).unlink(missing_ok=True)
        return [f"{d.message}" + (f" ({d.hint})" if d.hint else "") for d in diagnostics]

    # -- pieces --------------------------------------------------------------------------
    def location(self) -> tuple[str, dict[str, Any]] | None:
        """Ask for one named location (empty name: no more); re-ask until it validates."""
        locations = self.data.setdefault("scene", {}).setdefault("locations", {})
        while True:
            name = self.asker.text("location name (empty: done)")
            if not name:
                return None
            xyz = _vector(self.asker.text(f"{name}: position x y z [m]", check=_numbers(3)))
            unit = "deg" if self.deg else "rad"
            rpy = _vector(
                self.asker.text(
                    f"{name}: orientation roll pitch yaw [{unit}]",
                    "0 180 0" if self.deg else "0 3.14159 0",
                    _numbers(3),
                )
            )
            # The location is checked as the goal of a probe segment: reachable, free, in limits.
            probe = {
                "id": "check-location",
                "plan": {"technique": "user_defined", "goal": {"location": name}},
                "behavior": "limited_time_stop",
            }
            trial = copy.deepcopy(self.data)
            trial["scene"]["locations"][name] = {"xyz": xyz, "rpy": rpy}
            trial.setdefault("segments", []).append(probe)
            found = self.problems(trial)
            if found:  # only what this location adds to what was wrong before it
                known = set(self.problems(self.data))
                found = [p for p in found if p not in known]
            if not found:
                locations[name] = {"xyz": xyz, "rpy": rpy}
                return name, locations[name]
            self.asker.say(f"{name} is not usable: " + "; ".join(found))

    def target(self, prompt: str) -> dict[str, Any]:
        """A goal or waypoint: a named location (optionally offset), a tool pose, or joints."""
        names = list(self.data.get("scene", {}).get("locations", {}))
        kinds = ["location", "pose", "joints"] if names else ["pose", "joints"]
        kind = self.asker.choice(f"{prompt}: as", kinds, kinds[0])
        unit = "deg" if self.deg else "rad"
        if kind == "location":
            name = self.asker.choice(f"{prompt}: location", names)
            offset = _vector(
                self.asker.text(f"{prompt}: offset dx dy dz [m]", "0 0 0", _numbers(3))
            )
            return {"location": name, **({"offset": offset} if any(offset) else {})}
        if kind == "pose":
            xyz = _vector(self.asker.text(f"{prompt}: position x y z [m]", check=_numbers(3)))
            rpy = _vector(
                self.asker.text(f"{prompt}: orientation roll pitch yaw [{unit}]", check=_numbers(3))
            )
            return {"pose": {"xyz": xyz, "rpy": rpy}}
        return {"joints": _vector(self.asker.text(f"{prompt}: joints [{unit}]", check=_numbers(6)))}

    def segment(self, existing: dict[str, Any] | None = None) -> dict[str, Any] | None:
        """Ask for one segment; re-ask until ``paci validate`` accepts it. None: no more."""
        while True:
            default_id = existing["id"] if existing else ""
            sid = self.asker.text("segment id (empty: done)", default_id)
            if not sid:
                return None
            old_text = str((existing or {}).get("description", ""))
            description = self.asker.text(f"{sid}: description (empty: none)", old_text)
            current = (existing or {}).get("plan", {}).get("technique")
            technique = self.asker.choice(
                f"{sid}: technique", TECHNIQUES, current or "user_defined"
            )
            plan: dict[str, Any] = {"technique": technique}
            if technique in ("user_defined", "human_occupancy_volumes"):
                plan["goal"] = self.target(f"{sid}: goal")
                planner = self.asker.choice(f"{sid}: planner", list(PLANNERS), "RRTConnect")
                if planner != "RRTConnect":
                    plan["planner"] = planner
                if technique == "human_occupancy_volumes":
                    plan["volumes"] = self.asker.text(f"{sid}: occupancy file")
            elif technique == "relevant_trajectory":
                count = int(self.asker.text(f"{sid}: how many waypoints", "1", _number(0, 50)))
                plan["waypoints"] = [self.target(f"{sid}: waypoint {k + 1}") for k in range(count)]
                legs = self.asker.choice(f"{sid}: legs", ["auto", "joint", "cartesian"], "auto")
                if legs != "auto":
                    plan["interpolation"] = legs
            else:
                action = self.asker.choice(f"{sid}: action", ["open", "close", "wait"])
                plan["action"] = action
                if action != "wait":
                    plan["width"] = (
                        float(self.asker.text(f"{sid}: width [mm]", check=_number(0, 80))) / 1000.0
                    )
            if technique != "tool_operation":
                for factor in ("velocity", "acceleration"):
                    scale = float(
                        self.asker.text(f"{sid}: {factor} scale (0, 1]", "1", _number(0, 1))
                    )
                    if scale != 1.0:
                        plan[f"{factor}_scale"] = scale
            if technique == "tool_operation" and plan["action"] == "wait":
                behavior: Any = "human_contact"
                self.asker.say(f"{sid}: a wait is supervised by human_contact")
            else:
                kind = self.asker.choice(f"{sid}: behaviour", MOTION_BEHAVIORS, "limited_time_stop")
                costs = self.asker.text(f"{sid}: cost overrides, e.g. replan.base=4 (empty: none)")
                behavior = kind
                if costs:
                    table: dict[str, dict[str, float]] = {}
                    for item in costs.replace(",", " ").split():
                        key, _, value = item.partition("=")
                        controller, _, term = key.partition(".")
                        table.setdefault(controller, {})[term] = float(value)
                    behavior = {"kind": kind, "costs": table}
            entry: dict[str, Any] = {"id": sid}
            if description:
                entry["description"] = description
            entry |= {"plan": plan, "behavior": behavior}
            trial = copy.deepcopy(self.data)
            segments = trial.setdefault("segments", [])
            if existing is not None:
                segments[[s["id"] for s in segments].index(existing["id"])] = entry
            else:
                segments.append(entry)
            found = self.problems(trial, plan=self.plan)
            if not found:
                return entry
            self.asker.say(f"segment {sid} is not valid yet: " + "; ".join(found))


def new_task(asker: Asker, folder: Path, plan: bool = False) -> dict[str, Any]:
    """Ask for a whole task; return its data (validated; with ``plan``, each segment planned)."""
    data: dict[str, Any] = {"version": 1}
    data["name"] = asker.text("task name", check=lambda a: None if a.strip() else "a name")
    data["units"] = {"angles": asker.choice("angles in", ["deg", "rad"], "deg")}
    data["robot"] = {"model": asker.choice("robot", ["edo"], "edo")}
    scene_from = asker.text("take the scene from a task file (empty: an empty table)")
    if scene_from:
        from paci_cli.spec.load import load_task_data

        source = (folder / scene_from).resolve()
        scene, _ = load_task_data(source, scene_from)
        data["scene"] = plain(scene.get("scene", {}))
    else:
        data["scene"] = {"obstacles": [dict(DEFAULT_TABLE)], "locations": {}}
    wizard = Wizard(asker, data, folder, plan)
    while wizard.location() is not None:
        pass
    data["segments"] = []
    while True:
        entry = wizard.segment()
        if entry is None:
            break
        data["segments"].append(entry)
    if not data["segments"]:
        from paci_cli.errors import Diagnostic, UserError

        raise UserError(
            "no segments",
            [Diagnostic("paci new", 0, 0, "value", "a task needs at least one segment")],
        )
    return data


def plain(value: Any) -> Any:
    """Plain dicts and lists of a loaded (merged) task, safe to change and dump."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [plain(v) for v in value]
    return value


def edit_task(
    asker: Asker, data: dict[str, Any], folder: Path, plan: bool = False
) -> dict[str, Any] | None:
    """An edit session over ``data`` (list, add, modify, delete, move, location).

    Returns the edited task on ``save``, None on ``quit``.
    """
    data = copy.deepcopy(data)
    wizard = Wizard(asker, data, folder, plan)
    while True:
        ids = [s["id"] for s in data["segments"]]
        action = asker.choice(
            "edit", ["list", "add", "modify", "delete", "move", "location", "save", "quit"], "save"
        )
        if action == "list":
            for k, s in enumerate(data["segments"], start=1):
                behavior = (
                    s["behavior"] if isinstance(s["behavior"], str) else s["behavior"]["kind"]
                )
                asker.say(f"{k:2}. {s['id']}: {s['plan']['technique']}, {behavior}")
        elif action == "add":
            entry = wizard.segment()
            if entry is not None:
                data["segments"].append(entry)
        elif action == "modify":
            sid = asker.choice("segment to modify", ids)
            existing = data["segments"][ids.index(sid)]
            entry = wizard.segment(existing)
            if entry is not None:
                data["segments"][ids.index(sid)] = entry
        elif action == "delete":
            sid = asker.choice("segment to delete", ids)
            trial = copy.deepcopy(data)
            del trial["segments"][ids.index(sid)]
            if trial["segments"]:
                data = trial
                wizard.data = data
        elif action == "move":
            sid = asker.choice("segment to move", ids)
            position = int(asker.text("new position (1-based)", check=_number(0, len(ids))))
            entry = data["segments"].pop(ids.index(sid))
            data["segments"].insert(position - 1, entry)
        elif action == "location":
            found = wizard.location()
            if found is not None:
                name, pose = found
                data.setdefault("scene", {}).setdefault("locations", {})[name] = pose
        elif action == "save":
            problems = wizard.problems(data)
            if problems:
                asker.say("not saved: " + "; ".join(problems))
                continue
            return data
        else:
            return None


def derived(
    original: dict[str, Any],
    edited: dict[str, Any],
    parent: str,
    name: str | None = None,
    description: str | None = None,
) -> dict[str, Any]:
    """A task that ``extends`` ``parent`` and holds only what ``edited`` changes in ``original``.

    ``name`` and ``description`` are the derived task's (default: the edited task's).

    Raises:
        UserError: a deleted or reordered segment (``extends`` cannot express it).
    """
    from paci_cli.errors import Diagnostic, UserError

    before = [s["id"] for s in original["segments"]]
    after = [s["id"] for s in edited["segments"]]
    if after[: len(before)] != before:
        raise UserError(
            "cannot derive",
            [
                Diagnostic(
                    "--as",
                    0,
                    0,
                    "value",
                    "a derived task can change and append segments, not delete or reorder them",
                    "save the edited task as a file of its own (without --as)",
                )
            ],
        )
    out: dict[str, Any] = {"version": 1, "name": name or edited["name"], "extends": parent}
    if description:
        out["description"] = description
    elif edited.get("description") != original.get("description") and edited.get("description"):
        out["description"] = edited["description"]
    for key in ("robot", "defaults"):
        if edited.get(key) != original.get(key) and key in edited:
            out[key] = edited[key]
    scene = {}
    old_locations = original.get("scene", {}).get("locations", {})
    new_locations = {
        k: v
        for k, v in edited.get("scene", {}).get("locations", {}).items()
        if old_locations.get(k) != v
    }
    if new_locations:
        scene["locations"] = new_locations
    if edited.get("scene", {}).get("obstacles") != original.get("scene", {}).get("obstacles"):
        scene["obstacles"] = edited["scene"]["obstacles"]
    if scene:
        out["scene"] = scene
    segments = []
    for entry in edited["segments"]:
        if entry["id"] not in before:
            segments.append(entry)
            continue
        old = original["segments"][before.index(entry["id"])]
        changed = {k: v for k, v in entry.items() if k != "id" and old.get(k) != v}
        if changed:
            segments.append({"id": entry["id"], **changed})
    if segments:
        out["segments"] = segments
    return out


def dump_task(data: dict[str, Any]) -> str:
    """Commented YAML of a task: one block per section, one comment per segment."""

    def flow(value: Any) -> str:
        text = yaml.safe_dump(value, default_flow_style=True, sort_keys=False, width=1000)
        return text.removesuffix("\n").removesuffix("\n...").strip()

    lines = [
        f"# {data.get('name', 'task')}: written by paci new/edit (fields: docs/task-file.md)",
        f"version: {data['version']}",
        f"name: {flow(data['name'])}",
    ]
    for key in ("description", "extends"):
        if data.get(key):
            lines.append(f"{key}: {flow(data[key])}")
    if "units" in data:
        lines.append(f"units: {flow(data['units'])}")
    if "robot" in data:
        lines.append(f"robot: {flow(data['robot'])}")
    if data.get("scene"):
        lines += ["", "scene:"]
        scene = data["scene"]
        if "obstacles" in scene:
            lines.append("  obstacles:" + (" []" if not scene["obstacles"] else ""))
            lines += [f"    - {flow(o)}" for o in scene["obstacles"]]
        if "locations" in scene:
            lines.append("  locations:" + (" {}" if not scene["locations"] else ""))
            lines += [f"    {name}: {flow(pose)}" for name, pose in scene["locations"].items()]
    if "defaults" in data:
        lines += ["", f"defaults: {flow(data['defaults'])}"]
    if data.get("segments"):
        lines += ["", "segments:"]
        for k, s in enumerate(data["segments"], start=1):
            behavior = s.get("behavior")
            kind = behavior if isinstance(behavior, str) else (behavior or {}).get("kind", "")
            technique = s.get("plan", {}).get("technique", "")
            what = ", ".join(p for p in (technique, kind) if p) or "changes"
            lines.append(f"  # {what}" if "extends" in data else f"  # {k}. {what}")
            lines.append(f"  - id: {flow(s['id'])}")
            for key in ("description", "plan", "behavior"):
                if key in s:
                    lines.append(f"    {key}: {flow(s[key])}")
    return "\n".join(lines) + "\n"
