"""Asking a technique's fields (from its model) and choosing the behaviours that fit it."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from paci_cli.authoring import checks
from paci_cli.authoring.fields import FieldQuestion
from paci_cli.authoring.questions import Check

if TYPE_CHECKING:
    from paci_cli.authoring.wizard import Wizard

MAX_WAYPOINTS = 50
"""Most waypoints the wizard asks for in one segment."""


def fitting_behaviors(plan: dict[str, Any]) -> list[str]:
    """The behaviours the validator accepts over ``plan`` (every one if the plan is invalid)."""
    import yaml

    from paci_cli.behaviors import BEHAVIORS
    from paci_cli.errors import UserError
    from paci_cli.formats.yaml_loader import YamlLoadError, parse_yaml_text
    from paci_cli.spec.checks import check_behaviors
    from paci_cli.spec.load import LoadedTask, validate_task_data

    out = []
    for kind in BEHAVIORS.kinds():
        probe = {
            "version": 1,
            "name": "probe",
            "segments": [{"id": "s", "plan": plan, "behavior": kind}],
        }
        try:
            data = parse_yaml_text(yaml.safe_dump(probe), "probe")
            task = validate_task_data(data, "probe")
        except (UserError, YamlLoadError):
            return BEHAVIORS.kinds()
        if not check_behaviors(LoadedTask(task, Path("probe"), "probe", data)):
            out.append(kind)
    return out or BEHAVIORS.kinds()


def ask_field(wizard: Wizard, sid: str, fq: FieldQuestion, old: Any) -> tuple[bool, Any]:
    """Ask one technique field; (False, None) when it is left out of the plan block."""
    label = f"{sid}: {fq.label}"
    if fq.kind == "target":
        value = wizard.target(label, fq.start, old)
        return (value != "previous" or fq.required), value
    if fq.kind == "targets":
        olds = old if isinstance(old, list) else []
        count = int(
            wizard.asker.text(
                f"{sid}: how many {fq.label}",
                str(len(olds) or 1),
                checks.integer(1, MAX_WAYPOINTS),
            )
        )
        items = [
            wizard.target(
                f"{sid}: {fq.label[:-1] if fq.label.endswith('s') else fq.label} {k + 1}",
                False,
                olds[k] if k < len(olds) else None,
            )
            for k in range(count)
        ]
        return True, items
    if fq.kind in ("choice", "flag"):
        options = list(fq.choices) if fq.kind == "choice" else ["yes", "no"]
        default = fq.default if fq.kind == "choice" else ("yes" if fq.default else "no")
        if not fq.required and fq.default is None:
            options, default = ["default", *options], "default"
        current = old if old is not None else default
        if fq.kind == "flag" and old is not None:
            current = "yes" if old else "no"
        answer = wizard.asker.choice(
            label, options, str(current) if str(current) in options else None
        )
        if answer == "default":
            return False, None
        chosen: Any = answer if fq.kind == "choice" else answer == "yes"
        return chosen != fq.default or fq.required, chosen
    unit = f" [{fq.unit}]" if fq.unit else ""
    bounds = f" {fq.bounds()}" if fq.bounds() else ""
    empty = (
        "" if fq.required else f" (empty: {'none' if fq.default is None else spell(fq.default)})"
    )
    prompt = f"{label}{unit}{bounds}{empty}"
    shown = spell(old, scale=fq.scale) if old is not None else ""
    if fq.kind == "text":
        text = wizard.asker.text(
            prompt, shown, checks.nonempty("an answer") if fq.required else checks.one_line
        )
        return bool(text), text or None
    answer = wizard.asker.text(prompt, shown, _number_check(fq))
    if not answer:
        return False, None
    values = [round(v * fq.scale, 12) for v in checks.vector(answer)]
    if fq.kind == "integer":
        return values[0] != fq.default or fq.required, int(values[0])
    if fq.kind == "number":
        if fq.unit == "mm" and 0 < values[0] / fq.scale < 1:
            wizard.asker.say(
                f"warning: {label} {answer} mm is less than a millimetre; if you meant "
                f"{answer} m, answer {values[0] / fq.scale * 1000:g} (mm)"
            )
        return values[0] != fq.default or fq.required, values[0]
    return True, values


def _number_check(fq: FieldQuestion) -> Check:
    count = None if fq.kind == "numbers" else 1

    def check(answer: str) -> str | None:
        if not answer and not fq.required:
            return None
        problem = checks.numbers(count)(answer)
        if problem is not None:
            within = f" in {fq.bounds()}" if fq.bounds() else ""
            return f"a number{within}" if count == 1 else problem
        values = [v * fq.scale for v in checks.vector(answer)]
        if fq.kind == "integer" and any(v != int(v) for v in values):
            return "a whole number"
        for value in values:
            problem = fq.check_number(value)
            if problem is not None:
                return problem
        return None

    return check


def spell(value: Any, default: str = "", scale: float = 1.0) -> str:
    """An old value as an answer: numbers separated by spaces."""
    if value is None:
        return default
    if isinstance(value, list):
        return " ".join(spell(v, scale=scale) for v in value)
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int | float):
        number = round(value / scale, 12)
        return str(int(number)) if float(number).is_integer() else repr(float(number))
    return str(value)
