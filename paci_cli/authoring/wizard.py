"""Guided authoring (paper §4, GUI): locations, targets and segments, each checked at once.

The :class:`Wizard` walks the tables of :mod:`paci_cli.authoring.table` through an
:class:`~paci_cli.authoring.questions.Asker`. Techniques and behaviours come from their
registries: a technique's questions from its model (:mod:`paci_cli.authoring.fields`), the
behaviours offered from the validator's own rule of which behaviour supervises what, the cost
overrides from the behaviour's controllers. Every location is checked by IK and every segment by
``paci validate`` as soon as it is entered, and asked again when it does not pass.
"""

from __future__ import annotations

import copy
import os
import tempfile
from pathlib import Path
from typing import Any

from paci_cli.authoring import checks
from paci_cli.authoring.fields import technique_questions
from paci_cli.authoring.files import dump_task
from paci_cli.authoring.questions import Asker, Check
from paci_cli.authoring.table import LOCATION, SEGMENT, TARGET, Question, question
from paci_cli.authoring.technique import ask_field, fitting_behaviors, spell

PROBE = "check-location"
"""Id of the probe segment a new location is checked with (never shown)."""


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
        self._joints: tuple[str, list[str] | str] | None = None

    @property
    def deg(self) -> bool:
        """Angles in degrees."""
        units = self.data.get("units")
        return isinstance(units, dict) and units.get("angles") == "deg"

    @property
    def unit(self) -> str:
        """The file's angle unit."""
        return "deg" if self.deg else "rad"

    def ask(
        self, entry: Question, check: Check | None = None, default: str = "", **fill: str
    ) -> str:
        """Ask the text question ``entry`` (its prompt filled with ``fill``)."""
        return self.asker.text(entry.prompt.format(unit=self.unit, **fill), default, check)

    # -- checks --------------------------------------------------------------------------
    def problems(self, data: dict[str, Any], plan: bool = False) -> list[str]:
        """What ``paci validate`` (and, with ``plan``, ``paci compile``) says of ``data``.

        ``data`` is written to a temporary file beside the task, so relative paths resolve.
        """
        from paci_cli.api import compile_task, validate_task_file
        from paci_cli.errors import Diagnostic, UserError

        try:
            fd, name = tempfile.mkstemp(suffix=".yaml", dir=self.folder, prefix=".paci-new-")
        except OSError as exc:
            message = f"cannot write a trial file into {self.folder}: {exc.strerror}"
            raise UserError(
                "cannot check", [Diagnostic(str(self.folder), 0, 0, "file-not-found", message)]
            ) from None
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as handle:
                handle.write(dump_task(data))
            report = validate_task_file(Path(name), name)  # relative paths resolve from it
            diagnostics = [d for d in report.diagnostics if d.severity == "error"]
            for warning in report.diagnostics:
                if f"'{PROBE}'" in warning.message:  # the probe is not the user's segment
                    continue
                if warning.severity == "warning" and warning.message not in self._warned:
                    self._warned.add(warning.message)
                    self.asker.say(f"warning: {warning.message}")
            if plan and report.ok:
                try:
                    compile_task(Path(name), display=name)
                except UserError as exc:
                    diagnostics += exc.diagnostics
        finally:
            Path(name).unlink(missing_ok=True)
        found: list[str] = []
        for d in diagnostics:
            text = d.message.replace(f"segment '{PROBE}' goal: ", "").replace(f"'{PROBE}'", "it")
            text += f" ({d.hint})" if d.hint else ""
            if text not in found:
                found.append(text)
        return found

    def joint_names(self) -> list[str] | str:
        """The robot's joint names (or why they are unknown), cached per robot block."""
        from paci_cli.authoring.robot import joint_names

        key = repr(self.data.get("robot"))
        if self._joints is None or self._joints[0] != key:
            self._joints = (key, joint_names(self.data.get("robot") or {}, self.folder, self.deg))
        return self._joints[1]

    # -- locations -----------------------------------------------------------------------
    def location(self) -> tuple[str, dict[str, Any]] | None:
        """Ask for one named location (empty name: no more); re-ask until it validates."""
        if not isinstance(self.data.get("scene"), dict):
            self.data["scene"] = {}
        scene = self.data["scene"]
        if not isinstance(scene.get("locations"), dict):
            scene["locations"] = {}
        locations = scene["locations"]
        while True:
            name = self.ask(question(LOCATION, "location_name"), checks.identifier())
            if not name:
                return None
            xyz = checks.vector(
                self.ask(question(LOCATION, "position"), checks.numbers(3), name=name)
            )
            rpy = checks.vector(
                self.ask(
                    question(LOCATION, "orientation"),
                    checks.numbers(3),
                    "0 180 0" if self.deg else "0 3.14159 0",
                    name=name,
                )
            )
            # Checked as the goal of a probe segment: reachable, free, in limits.
            probe = {
                "id": PROBE,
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
            self.asker.say(f"location {name} is not usable: " + "; ".join(found))

    # -- targets -------------------------------------------------------------------------
    def target(self, prompt: str, start: bool = False, old: Any = None) -> Any:
        """A goal, start or waypoint: a location (with an offset), a tool pose, or joints."""
        names = list((self.data.get("scene") or {}).get("locations") or {})
        kinds = (
            (["previous"] if start else []) + (["location"] if names else []) + ["pose", "joints"]
        )
        was = next(
            (k for k in ("location", "pose", "joints") if isinstance(old, dict) and k in old), None
        )
        kind = self.asker.choice(
            question(TARGET, "as").prompt.format(prompt=prompt),
            kinds,
            was if was in kinds else kinds[0],
        )
        old = old if isinstance(old, dict) and kind in old else {}
        if kind == "previous":
            return "previous"
        if kind == "location":
            name = self.asker.choice(
                question(TARGET, "location").prompt.format(prompt=prompt),
                names,
                old.get("location") if old.get("location") in names else None,
            )
            offset = checks.vector(
                self.ask(
                    question(TARGET, "offset"),
                    checks.numbers(3),
                    spell(old.get("offset"), "0 0 0"),
                    prompt=prompt,
                )
            )
            return {"location": name, **({"offset": offset} if any(offset) else {})}
        if kind == "pose":
            pose = old.get("pose") if isinstance(old.get("pose"), dict) else {}
            xyz = checks.vector(
                self.ask(
                    question(TARGET, "position"),
                    checks.numbers(3),
                    spell(pose.get("xyz")),
                    prompt=prompt,
                )
            )
            rpy = checks.vector(
                self.ask(
                    question(TARGET, "orientation"),
                    checks.numbers(3),
                    spell(pose.get("rpy")),
                    prompt=prompt,
                )
            )
            return {"pose": {"xyz": xyz, "rpy": rpy}}
        names_or_why = self.joint_names()
        if isinstance(names_or_why, str):
            check: Check = checks.numbers(None, "joint values")
            joints = f"(robot not loaded: {names_or_why})"
        else:
            check = checks.numbers(len(names_or_why), "joint values, one per joint")
            joints = " ".join(names_or_why)
        values = self.ask(
            question(TARGET, "joints"),
            check,
            spell(old.get("joints")),
            prompt=prompt,
            joints=joints,
        )
        return {"joints": checks.vector(values)}

    # -- technique fields ----------------------------------------------------------------
    # -- segments ------------------------------------------------------------------------
    def segment(self, existing: dict[str, Any] | None = None) -> dict[str, Any] | None:
        """Ask for one segment (the SEGMENT table); re-ask until it validates. None: no more."""
        while True:
            state: dict[str, Any] = {"existing": existing or {}}
            for entry in SEGMENT:
                if not getattr(self, f"ask_{entry.key}")(entry, state):
                    return None
            sid = state["sid"]
            item: dict[str, Any] = {"id": sid}
            if state["description"]:
                item["description"] = state["description"]
            behavior: Any = {"kind": state["kind"], **state["behavior_fields"]}
            if state["costs"]:
                behavior["costs"] = state["costs"]
            item |= {
                "plan": state["plan"],
                "behavior": behavior if len(behavior) > 1 else state["kind"],
            }
            trial = copy.deepcopy(self.data)
            segments = trial.setdefault("segments", [])
            if existing is not None:
                segments[[s.get("id") for s in segments].index(existing["id"])] = item
            else:
                segments.append(item)
            found = self.problems(trial, plan=self.plan)
            if not found:
                return item
            self.asker.say(f"segment {sid} is not valid yet: " + "; ".join(found))

    def ask_segment_id(self, entry: Question, state: dict[str, Any]) -> bool:
        """The id (empty: no more segments)."""
        old = state["existing"].get("id", "")
        taken = [s.get("id") for s in self.data.get("segments") or [] if s.get("id") != old]
        state["sid"] = self.ask(entry, checks.identifier(taken), str(old))
        return bool(state["sid"])

    def ask_description(self, entry: Question, state: dict[str, Any]) -> bool:
        """An optional description."""
        old = str(state["existing"].get("description", ""))
        state["description"] = self.ask(entry, checks.one_line, old, sid=state["sid"])
        return True

    def ask_technique(self, entry: Question, state: dict[str, Any]) -> bool:
        """One of the registered techniques."""
        from paci_cli.techniques import TECHNIQUES

        kinds = TECHNIQUES.kinds()
        old = (state["existing"].get("plan") or {}).get("technique")
        default = old if old in kinds else ("user_defined" if "user_defined" in kinds else kinds[0])
        state["technique"] = self.asker.choice(
            entry.prompt.format(sid=state["sid"]), kinds, default
        )
        return True

    def ask_fields(self, entry: Question, state: dict[str, Any]) -> bool:
        """The technique's own fields (from its model)."""
        from paci_cli.techniques import TECHNIQUES

        technique = state["technique"]
        old_plan = state["existing"].get("plan") or {}
        old_plan = old_plan if old_plan.get("technique") == technique else {}
        plan: dict[str, Any] = {"technique": technique}
        for fq in technique_questions(TECHNIQUES.get(technique)):
            if any(str(plan.get(k)) not in values for k, values in fq.when.items()):
                continue
            keep, value = ask_field(self, state["sid"], fq, old_plan.get(fq.name))
            if keep:
                plan[fq.name] = value
        state["plan"] = plan
        return True

    def ask_behavior(self, entry: Question, state: dict[str, Any]) -> bool:
        """A behaviour that fits the technique (asked only when more than one does)."""
        sid = state["sid"]
        kinds = fitting_behaviors(state["plan"])
        old = state["existing"].get("behavior")
        old_kind = old if isinstance(old, str) else (old or {}).get("kind")
        if len(kinds) == 1:
            state["kind"] = kinds[0]
            self.asker.say(f"{sid}: supervised by {kinds[0]} (the only behaviour that fits)")
        else:
            default = (
                old_kind
                if old_kind in kinds
                else ("limited_time_stop" if "limited_time_stop" in kinds else kinds[0])
            )
            state["kind"] = self.asker.choice(entry.prompt.format(sid=sid), kinds, default)
        from paci_cli.behaviors import BEHAVIORS
        from paci_cli.behaviors.base import BehaviorSpec

        # fields the wizard does not ask (distances) stay as the file had them
        same = isinstance(old, dict) and old.get("kind") == state["kind"]
        fields = {k: v for k, v in old.items() if k not in ("kind", "costs")} if same else {}
        spec = BEHAVIORS.get(state["kind"])
        for fq in technique_questions(spec):  # the behaviour's own fields, if it declares any
            if fq.name not in BehaviorSpec.model_fields:
                keep, value = ask_field(self, sid, fq, fields.get(fq.name))
                fields.pop(fq.name, None)
                if keep:
                    fields[fq.name] = value
        state["behavior_fields"] = fields
        state["costs"] = None
        return True

    def ask_costs(self, entry: Question, state: dict[str, Any]) -> bool:
        """Cost overrides of the behaviour's controllers."""
        from paci_cli.behaviors import BEHAVIORS
        from paci_cli.behaviors.base import CostOverride

        spec = BEHAVIORS.get(state["kind"])
        controllers = tuple(spec.controllers)
        if not any(any(c) for c in spec.default_costs.values()):  # no cost that does anything
            return True
        old = state["existing"].get("behavior")
        old_costs = (
            old.get("costs") if isinstance(old, dict) and old.get("kind") == state["kind"] else None
        )
        shown = " ".join(
            f"{c}.{t}={spell(v)}"
            for c, terms in (old_costs or {}).items()
            for t, v in (terms or {}).items()
        )
        answer = self.ask(
            entry,
            checks.costs(controllers, tuple(CostOverride.model_fields)),
            shown,
            sid=state["sid"],
            example=f"{controllers[-1]}.base=4",
        )
        state["costs"] = checks.parse_costs(answer) if answer else None
        return True
