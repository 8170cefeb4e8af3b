"""``paci new`` and ``paci edit`` sessions: the TASK and EDIT tables, walked in order.

``new_task`` asks for the robot (a registered one or a URDF), the scene, named locations and the
segments; ``edit_task`` lists, adds, modifies, deletes and moves segments and locations.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

from paci_cli.authoring import checks
from paci_cli.authoring.files import plain
from paci_cli.authoring.questions import Asker
from paci_cli.authoring.robot import URDF, UrdfAnswers, read_urdf, robot_choices, urdf_model
from paci_cli.authoring.table import EDIT, TASK, Question, question
from paci_cli.authoring.wizard import Wizard

DEFAULT_TABLE = {
    "name": "table",
    "kind": "box",
    "size": [1.2, 1.0, 0.04],
    "pose": {"xyz": [0.25, 0, -0.02]},
}


class NewTask(Wizard):
    """The TASK table: one ``ask_<key>`` per entry, in the table's order."""

    def __init__(self, asker: Asker, folder: Path, plan: bool = False) -> None:
        super().__init__(asker, {"version": 1}, folder, plan)
        self.urdf: UrdfAnswers | None = None
        self.tool_frame = ""

    def run(self) -> dict[str, Any]:
        """Ask every question of the task; return its data."""
        for entry in TASK:
            getattr(self, f"ask_{entry.key}")(entry)
        return self.data

    def ask_name(self, entry: Question) -> None:
        """The task's name."""
        self.data["name"] = self.ask(entry, checks.nonempty("a name"))

    def ask_angles(self, entry: Question) -> None:
        """The angle unit of the file (and of the answers)."""
        self.data["units"] = {"angles": self.asker.choice(entry.prompt, ["deg", "rad"], "deg")}

    def ask_robot(self, entry: Question) -> None:
        """A registered robot, or ``urdf``."""
        choices = robot_choices()
        model = self.asker.choice(entry.prompt, choices, "edo" if "edo" in choices else choices[0])
        if model != URDF:
            self.data["robot"] = {"model": model}

    def _check_urdf(self, answer: str) -> str | None:
        found = read_urdf(self.folder, answer)
        if isinstance(found, str):
            return found
        self.urdf = found
        return None

    def ask_urdf(self, entry: Question) -> None:
        """The URDF file (a URDF robot only)."""
        if "robot" not in self.data:
            self.ask(entry, self._check_urdf)

    def ask_tool_frame(self, entry: Question) -> None:
        """One of the URDF's links (a URDF robot only)."""
        if "robot" not in self.data and self.urdf is not None:
            links = self.urdf.links
            self.tool_frame = self.asker.choice(entry.prompt, links, links[-1])

    def ask_acceleration(self, entry: Question) -> None:
        """One acceleration limit for every joint; the robot is loaded to check it."""
        if "robot" in self.data or self.urdf is None:
            return
        urdf = self.urdf

        def check(answer: str) -> str | None:
            problem = checks.number(0.0, 1e6)(answer)
            if problem is not None:
                return problem
            from paci_cli.authoring.robot import joint_names

            model = urdf_model(urdf, self.tool_frame, checks.vector(answer)[0])
            found = joint_names({"model": model}, self.folder, self.deg)
            return found if isinstance(found, str) else None

        value = checks.vector(self.ask(entry, check, "360" if self.deg else "6.28"))[0]
        self.data["robot"] = {"model": urdf_model(urdf, self.tool_frame, value)}

    def ask_gripper(self, entry: Question) -> None:
        """The gripper of a URDF robot, in mm (empty: none)."""
        model = (self.data.get("robot") or {}).get("model")
        if self.urdf is None or not isinstance(model, dict):
            return

        def check(answer: str) -> str | None:
            if not answer:
                return None
            values = checks.parse_numbers(answer)
            if values is None or len(values) != 3:
                return "give min width, max width and speed, e.g. 0 80 40"
            low, high, speed = values
            if not (0 <= low < high and speed > 0):
                return "0 <= min width < max width, and speed > 0"
            return None

        answer = self.ask(entry, check)
        if answer:
            low, high, speed = (round(v / 1000.0, 12) for v in checks.vector(answer))
            model["gripper"] = {"min_width": low, "max_width": high, "speed": speed}

    def _check_scene(self, answer: str) -> str | None:
        from paci_cli.errors import UserError
        from paci_cli.spec.load import load_task_data

        if not answer:
            self.data["scene"] = {"obstacles": [dict(DEFAULT_TABLE)], "locations": {}}
            return None
        try:
            source = (self.folder / answer).resolve()
            merged, _ = load_task_data(source, answer)
        except UserError as exc:
            first = exc.diagnostics[0] if exc.diagnostics else None
            if first is not None and first.code == "file-not-found":
                return f"no task file {answer!r} (leave the answer empty for an empty table)"
            where = f" ({first.file}:{first.line}:{first.col}: {first.message})" if first else ""
            return f"cannot take the scene from {answer!r}{where}"
        except (OSError, ValueError, RuntimeError) as exc:
            return f"cannot read {answer!r}: {exc}"
        scene = plain(merged.get("scene") or {})
        if not isinstance(scene, dict):
            return f"{answer} has no scene mapping"
        units = merged.get("units")
        source_deg = isinstance(units, dict) and units.get("angles") == "deg"
        if source_deg != self.deg:  # rpy written in the other unit
            factor = 180.0 / math.pi if self.deg else math.pi / 180.0
            for pose in (scene.get("locations") or {}).values():
                if isinstance(pose, dict) and isinstance(pose.get("rpy"), list):
                    pose["rpy"] = [round(float(a) * factor, 9) for a in pose["rpy"]]
        self.data["scene"] = scene
        return None

    def ask_scene(self, entry: Question) -> None:
        """The scene: copied from a task file, or an empty table."""
        self.ask(entry, self._check_scene)

    def ask_locations(self, entry: Question) -> None:
        """Named locations, until an empty name."""
        while self.location() is not None:
            pass

    def ask_segments(self, entry: Question) -> None:
        """Segments, until an empty id (at least one)."""
        self.data["segments"] = []
        while True:
            item = self.segment()
            if item is not None:
                self.data["segments"].append(item)
            elif self.data["segments"]:
                return
            else:
                self.asker.say("a task needs at least one segment")


def new_task(asker: Asker, folder: Path, plan: bool = False) -> dict[str, Any]:
    """Ask for a whole task; return its data (validated; with ``plan``, each segment planned)."""
    return NewTask(asker, folder, plan).run()


def edit_task(
    asker: Asker, data: dict[str, Any], folder: Path, plan: bool = False
) -> dict[str, Any] | None:
    """An edit session over ``data`` (the EDIT table's menu).

    Returns the edited task on ``save``, None on ``quit``.
    """
    data = copy.deepcopy(data)
    wizard = Wizard(asker, data, folder, plan)
    menu = ["list", "add", "modify", "delete", "move", "location", "save", "quit"]
    while True:
        segments = data.get("segments") or []
        ids = [str(s.get("id")) for s in segments]
        action = asker.choice(question(EDIT, "action").prompt, menu, "save")
        if action == "list":
            for k, s in enumerate(segments, start=1):
                behavior = s.get("behavior")
                kind = behavior if isinstance(behavior, str) else (behavior or {}).get("kind")
                asker.say(f"{k:2}. {s.get('id')}: {(s.get('plan') or {}).get('technique')}, {kind}")
        elif action == "add":
            item = wizard.segment()
            if item is not None:
                segments.append(item)
        elif action in ("modify", "delete", "move") and not ids:
            asker.say("the task has no segments")
        elif action == "modify":
            sid = asker.choice(question(EDIT, "modify").prompt, ids)
            item = wizard.segment(segments[ids.index(sid)])
            if item is not None:
                segments[ids.index(sid)] = item
        elif action == "delete":
            sid = asker.choice(question(EDIT, "delete").prompt, ids)
            if len(ids) > 1:
                del segments[ids.index(sid)]
            else:
                asker.say("a task needs at least one segment: not deleted")
        elif action == "move":
            sid = asker.choice(question(EDIT, "move").prompt, ids)
            text = asker.text(question(EDIT, "position").prompt, check=checks.integer(1, len(ids)))
            segments.insert(int(text) - 1, segments.pop(ids.index(sid)))
        elif action == "location":
            wizard.location()
        elif action == "save":
            problems = wizard.problems(data)
            if problems:
                asker.say("not saved: " + "; ".join(problems))
                continue
            return data
        else:
            return None
