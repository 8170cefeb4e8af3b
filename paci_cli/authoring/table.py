"""The questions of ``paci new`` and ``paci edit``, in the order the wizard asks them.

This table is the one source of the question order: the wizard walks it (one ``ask_<key>``
handler per entry) and the authoring section of docs/task-file.md is generated from it
(:func:`questions_markdown`; a test keeps the two equal). The questions of each technique are
not listed here: they come from the technique's own model (:mod:`paci_cli.authoring.fields`).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Question:
    """One question.

    Attributes:
        key: the handler the wizard calls (``ask_<key>``) and the row's name in the docs.
        prompt: what is shown (``{sid}``, ``{name}``, ``{prompt}``, ``{unit}``, ``{joints}``
            are filled in).
        answer: what a valid answer is, in words.
        when: the condition under which it is asked, in words (empty: always).
    """

    key: str
    prompt: str
    answer: str
    when: str = ""


TASK: tuple[Question, ...] = (
    Question("name", "task name", "any text (the task's `name`)"),
    Question("angles", "angles in", "`deg` or `rad`: the unit of every angle asked after it"),
    Question("robot", "robot", "a registered robot (`paci kinds`) or `urdf`"),
    Question(
        "urdf",
        "URDF file",
        "path of the robot's URDF, relative to the task file's folder",
        "the robot is `urdf`",
    ),
    Question("tool_frame", "tool frame", "one of the URDF's links", "the robot is `urdf`"),
    Question(
        "acceleration",
        "acceleration limit of every joint [{unit}/s^2]",
        "a number > 0 (URDF has no acceleration limits)",
        "the robot is `urdf`",
    ),
    Question(
        "gripper",
        "gripper: min width, max width [mm] and finger speed [mm/s] (empty: no gripper)",
        "three numbers, 0 <= min < max, speed > 0; empty: a robot without gripper",
        "the robot is `urdf`",
    ),
    Question(
        "scene",
        "take the scene from a task file (empty: an empty table)",
        "a task file whose `scene` is copied, relative to the task file's folder; "
        "empty: a 1.2 m x 1.0 m table",
    ),
    Question("locations", "", "the location questions below, until an empty name"),
    Question("segments", "", "the segment questions below, until an empty id"),
)
"""``paci new``: the task, then its locations and segments."""

LOCATION: tuple[Question, ...] = (
    Question("location_name", "location name (empty: done)", "a name (letters, digits, `_.-`)"),
    Question("position", "{name}: position x y z [m]", "three numbers"),
    Question("orientation", "{name}: orientation roll pitch yaw [{unit}]", "three numbers"),
)
"""One named location; it is checked by inverse kinematics and asked again if unusable."""

SEGMENT: tuple[Question, ...] = (
    Question("segment_id", "segment id (empty: done)", "a new id (letters, digits, `_.-`)"),
    Question("description", "{sid}: description (empty: none)", "any text"),
    Question("technique", "{sid}: technique", "a registered technique (`paci kinds`)"),
    Question(
        "fields",
        "{sid}: <field>",
        "the technique's own fields, required ones first (see below)",
    ),
    Question(
        "behavior",
        "{sid}: behaviour",
        "a behaviour that can supervise the technique; then the behaviour's own fields, if its "
        "model declares any beyond the distances and costs every behaviour has",
        "more than one behaviour fits (a `wait` gets `human_contact`)",
    ),
    Question(
        "costs",
        "{sid}: cost overrides, e.g. {example} (empty: none)",
        "`controller.term=number` items, terms `base`, `dist`, `delay`",
        "the behaviour's default cost table is not all zeros (not for `human_contact`)",
    ),
)
"""One segment; it is validated as soon as it is complete and asked again if invalid."""

TARGET: tuple[Question, ...] = (
    Question("as", "{prompt}: as", "`location`, `pose` or `joints` (a start also `previous`)"),
    Question("location", "{prompt}: location", "a location of the scene", "as `location`"),
    Question("offset", "{prompt}: offset dx dy dz [m]", "three numbers", "as `location`"),
    Question("position", "{prompt}: position x y z [m]", "three numbers", "as `pose`"),
    Question(
        "orientation", "{prompt}: orientation roll pitch yaw [{unit}]", "three numbers", "as `pose`"
    ),
    Question(
        "joints",
        "{prompt}: joints {joints} [{unit}]",
        "one number per joint of the robot, in the order of its names",
        "as `joints`",
    ),
)
"""A goal, start or waypoint (a technique field whose type is a target)."""

EDIT: tuple[Question, ...] = (
    Question("derived_name", "name of the derived task", "any text", "with `--as`"),
    Question(
        "derived_description", "its description (empty: the original's)", "any text", "with `--as`"
    ),
    Question(
        "action",
        "edit",
        "`list`, `add`, `modify`, `delete`, `move`, `location`, `save` or `quit`; "
        "asked again after each action until `save` or `quit`",
    ),
    Question("modify", "segment to modify", "a segment id; then its segment questions", "`modify`"),
    Question("delete", "segment to delete", "a segment id", "`delete`"),
    Question("move", "segment to move", "a segment id", "`move`"),
    Question(
        "position",
        "new position (1-based)",
        "an integer from 1 to the number of segments",
        "`move`",
    ),
)
"""``paci edit``: a menu; ``add`` asks the segment questions, ``location`` the location ones."""

SECTIONS: tuple[tuple[str, tuple[Question, ...]], ...] = (
    ("paci new", TASK),
    ("each location", LOCATION),
    ("each segment", SEGMENT),
    ("each target (goal, start, waypoint)", TARGET),
    ("paci edit", EDIT),
)


def question(table: tuple[Question, ...], key: str) -> Question:
    """The entry ``key`` of ``table`` (KeyError if absent)."""
    for entry in table:
        if entry.key == key:
            return entry
    raise KeyError(key)


def questions_markdown() -> str:
    """The authoring section's question tables (docs/task-file.md), technique fields included."""
    from paci_cli.authoring.fields import technique_questions
    from paci_cli.techniques import TECHNIQUES

    out: list[str] = []
    for title, table in SECTIONS:
        out += [f"**{title}**", "", "| # | prompt | answer | asked when |", "|---|---|---|---|"]
        for k, entry in enumerate(table, start=1):
            prompt = f"`{entry.prompt}`" if entry.prompt else f"({entry.key})"
            out.append(f"| {k} | {prompt} | {entry.answer} | {entry.when or 'always'} |")
        out.append("")
    out += [
        "**the fields of each technique** (from its model; required first, then optional)",
        "",
        "| technique | fields asked, in order |",
        "|---|---|",
    ]
    for technique in TECHNIQUES:
        fields = ", ".join(q.describe() for q in technique_questions(technique.value))
        out.append(f"| `{technique.kind}` | {fields} |")
    return "\n".join(out) + "\n"
