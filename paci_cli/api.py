"""The library surface of paci: what the CLI (and users' scripts) call.

Functions here never print and never exit; they return results or raise :class:`PaciError`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from paci_cli.errors import Diagnostic, RobotModelError, TaskFileError, sort_diagnostics
from paci_cli.spec.load import LoadedTask, load_task


@dataclass
class ValidationReport:
    """The outcome of validating one task file.

    Attributes:
        file: the file as named by the user.
        diagnostics: every problem found, sorted by position.
        loaded: the loaded task when its schema was valid (semantic problems may remain).
    """

    file: str
    diagnostics: list[Diagnostic] = field(default_factory=list)
    loaded: LoadedTask | None = None

    @property
    def ok(self) -> bool:
        """True when no error was found."""
        return not any(d.severity == "error" for d in self.diagnostics)


def validate_task_file(
    path: Path, display: str | None = None, kinematics: bool = True
) -> ValidationReport:
    """Check a task file: YAML, schema, references, distances, limits, reachability, collisions.

    The last three (joint limits, IK reachability and collision of every target) run only
    with ``kinematics``, since they load the robot model.

    Args:
        path: the task file.
        display: the name to report it by (defaults to ``str(path)``).
        kinematics: also load the robot model and check every configuration.
    """
    from paci_cli.spec import checks
    from paci_cli.spec.robot import describe_robot

    name = display if display is not None else str(path)
    report = ValidationReport(name)
    try:
        loaded = load_task(path, name)
    except TaskFileError as exc:
        report.diagnostics = sort_diagnostics(exc.diagnostics)
        return report
    report.loaded = loaded
    problems: list[Diagnostic] = []
    problems += checks.check_ids(loaded)
    problems += checks.check_locations(loaded)
    problems += checks.check_files(loaded)
    problems += checks.check_behaviors(loaded)
    problems += checks.check_distances(loaded)
    description, robot_problems = describe_robot(loaded)
    problems += robot_problems
    if description is not None:
        problems += checks.check_gripper(loaded, description)
        if kinematics:
            from paci_cli.kin.robot import load_robot
            from paci_cli.spec.configurations import resolve_configurations

            try:
                robot = load_robot(description)
            except RobotModelError as exc:
                problems.append(loaded.diagnostic(("robot", "model"), "robot-model", str(exc)))
            else:
                problems += resolve_configurations(loaded, robot)[2]
    report.diagnostics = sort_diagnostics(problems)
    return report


def task_schema() -> dict[str, Any]:
    """The JSON Schema of the task file."""
    from paci_cli.spec.task import Task

    schema = Task.model_json_schema()
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        **schema,
        "title": "paci task file",
        "description": "A paci task: robot, scene, defaults and segments (docs/task-file.md).",
    }


def write_schemas(folder: Path) -> list[Path]:
    """Write every JSON Schema paci publishes into ``folder``; return the files written."""
    from paci_cli.io import atomic_write_text

    folder.mkdir(parents=True, exist_ok=True)
    target = folder / "task.schema.json"
    atomic_write_text(target, json.dumps(task_schema(), indent=2, sort_keys=True) + "\n")
    return [target]


@dataclass(frozen=True)
class KindInfo:
    """One registered kind, for ``paci kinds``."""

    family: str
    kind: str
    doc: str


def list_kinds() -> list[KindInfo]:
    """Every registered technique, behaviour, controller and robot model."""
    from paci_cli.behaviors import BEHAVIORS
    from paci_cli.controllers import CONTROLLERS
    from paci_cli.robots import BUILTIN_ROBOTS
    from paci_cli.techniques import TECHNIQUES

    out: list[KindInfo] = []
    for family, registry in (
        ("technique", TECHNIQUES),
        ("behavior", BEHAVIORS),
        ("controller", CONTROLLERS),
        ("robot", BUILTIN_ROBOTS),
    ):
        out += [KindInfo(family, e.kind, e.doc) for e in registry]
    return out
