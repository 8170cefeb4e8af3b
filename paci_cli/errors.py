"""Errors and diagnostics: the user-facing error interface of paci.

Every problem in a file paci reads becomes a :class:`Diagnostic`, printed as
``file:line:col: error[code]: message`` with an optional ``hint:`` line. Exceptions carry their
diagnostics; the CLI's single error boundary maps them to exit codes.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Literal

Severity = Literal["error", "warning"]

#: Every diagnostic code paci emits, with a one-line explanation (rendered in docs/diagnostics.md).
CODES: dict[str, str] = {
    "file-not-found": "a file named on the command line or in a task file does not exist",
    "file-too-large": "the file exceeds the size paci reads",
    "encoding": "the file is not UTF-8 text",
    "yaml-syntax": "the file is not well-formed YAML",
    "duplicate-key": "a mapping has the same key twice (YAML would silently keep the last)",
    "yaml-alias-bomb": "anchors and aliases expand to more nodes than paci reads",
    "yaml-tag": "a YAML tag paci does not accept (only plain data is allowed)",
    "not-a-mapping": "the document is not a mapping of fields",
    "unknown-field": "a field that the model does not have",
    "missing-field": "a required field is absent",
    "type": "a value of the wrong type",
    "value": "a value outside its allowed range or form",
    "unknown-kind": "a `kind` (technique, behaviour, shape) that is not registered",
    "unknown-planner": "a planner name the installed OMPL does not expose",
    "unknown-controller": "a cost-table entry for a controller the behaviour does not use",
    "unknown-robot": "a built-in robot model that does not exist",
    "unknown-location": "a reference to a location not defined in scene.locations",
    "duplicate-id": "two segments share the same id",
    "extends-cycle": "task files extend each other in a cycle",
    "units-mismatch": "a task file and the file it extends use different angle units",
    "unsupported-version": "the file's format version is not one paci reads",
    "dof": "a joint vector has the wrong number of values for the robot",
    "joint-limit": "a joint value lies outside the robot's position limits",
    "gripper-range": "a gripper width outside the gripper's range",
    "no-gripper": "a tool operation on a robot without a gripper",
    "gripper-direction": "an open that does not widen the gripper, or a close that does not narrow",
    "behavior-technique": "a behaviour that cannot supervise this technique",
    "clearance": "the inflation radius is not smaller than the reaction distance (d = t - R <= 0)",
    "distance-order": "safety distances are not ordered emergency < inflation-free clearance",
    "stopping-distance": "t - emergency distance is shorter than the robot's stopping distance",
    "unreachable": "no inverse-kinematics solution reaches the pose within the joint limits",
    "collision": "a configuration collides with the scene or with the robot itself",
    "planning-margin": "a robot link within the planner's clearance margin of an obstacle",
    "ik-branch": "a pose reached on another IK branch (a long motion), or an absent branch",
    "robot-model": "the robot model (URDF/SRDF) cannot be loaded",
    "plan-file": "a plan file that is malformed, of another version, edited, or for another robot",
    "plan-invalid": "a plan that breaks the robot's limits or safety distances, or is inconsistent",
    "too-large": "an input that asks for more work or memory than paci allows",
    "stale-plan": "the task file changed after the plan was compiled from it",
    "no-path": "the planner found no collision-free path within its budget of validity checks",
    "planner-guard": "a planner ran into its wall-clock guard (planning_time) before its budget",
    "line-unreachable": "a straight tool line leaves the reachable space or jumps IK branches",
    "line-collision": "a straight tool line collides",
    "retime": "no time parameterisation within the limits was found",
    "unsupported": "a feature this version of paci validates but cannot carry out yet",
    "trace-header": "a trace file without the expected header line",
    "trace-row": "a trace row with the wrong number of fields, or geometry and event mixed",
    "trace-value": "a trace value that is not a finite number, or a radius <= 0",
    "trace-order": "trace times that go back",
    "trace-event": "an unknown trace event",
    "trace-part": "a body part that first appears after the trace's first time stamp",
    "run-option": "a run option that does not fit the plan (segment, behaviour, rate)",
    "run-dir": "a run directory that is missing, unreadable or inconsistent",
    "edo": "the e.DO refused, failed or did not answer a command (the stream stopped)",
    "sweep-grid": "a sweep grid, segment choice or grid point that cannot be run (d = t - R <= 0)",
    "sweep-resume": "`sweep --resume` on a folder made by another sweep (grid, seed, plan, ...)",
    "sweep-results": "a sweep's results.csv that is damaged or holds rows of another sweep",
    "angle-units": "angles that look written in the other unit (radians in a degrees file)",
    "unknown-predictor": "a predictor of the human's motion that is not registered",
    "bag": "a ROS bag that cannot be read, lacks the skeleton topic, or holds a bad message",
    "source": "a --human source no kind reads, that is unreachable, or lacks its --map",
    "tune-space": "a tuning space, objective or constraint that cannot be searched (empty range)",
    "tune-study": "a tuning study that is missing, unreadable or was made with other settings",
}


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One located problem in an input file.

    Attributes:
        file: path of the file, as the user named it (or as resolved from a task file).
        line: 1-based line, or 0 when the problem has no position (e.g. a missing file).
        col: 1-based column, or 0 when unknown.
        code: a key of :data:`CODES`.
        message: what is wrong, in one sentence.
        hint: how to fix it (``did you mean …``), or ``None``.
        severity: ``error`` or ``warning``.
    """

    file: str
    line: int
    col: int
    code: str
    message: str
    hint: str | None = None
    severity: Severity = "error"

    def __post_init__(self) -> None:
        if self.code not in CODES:
            raise ValueError(f"unregistered diagnostic code {self.code!r}")

    def location(self) -> str:
        """Return ``file:line:col`` (or ``file`` when the position is unknown)."""
        if self.line <= 0:
            return self.file
        return f"{self.file}:{self.line}:{self.col}"

    def format_text(self) -> str:
        """Render as ``file:line:col: error[code]: message`` plus an indented hint line."""
        text = f"{self.location()}: {self.severity}[{self.code}]: {self.message}"
        if self.hint:
            text += f"\n    hint: {self.hint}"
        return text

    def format_github(self) -> str:
        """Render as a GitHub Actions workflow command (a CI annotation)."""
        props = [f"file={self.file}"]
        if self.line > 0:
            props += [f"line={self.line}", f"col={self.col}"]
        props.append(f"title={self.code}")
        message = self.message + (f" (hint: {self.hint})" if self.hint else "")
        message = message.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")
        return f"::{self.severity} {','.join(props)}::{message}"

    def to_json(self) -> dict[str, object]:
        """Return a JSON-serialisable dictionary."""
        return {
            "file": self.file,
            "line": self.line,
            "col": self.col,
            "severity": self.severity,
            "code": self.code,
            "message": self.message,
            "hint": self.hint,
        }


def sort_diagnostics(diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
    """Sort by file, then position, then code; drop exact duplicates."""
    unique = dict.fromkeys(diagnostics)
    return sorted(unique, key=lambda d: (d.file, d.line, d.col, d.code, d.message))


def render_json(diagnostics: Sequence[Diagnostic]) -> str:
    """Render diagnostics as a JSON document ``{"diagnostics": [...]}``."""
    return json.dumps({"diagnostics": [d.to_json() for d in diagnostics]}, indent=2)


class PaciError(Exception):
    """Base of every error paci raises on purpose."""

    exit_code = 3


class UserError(PaciError):
    """Bad input, infeasible plan, stale plan: the user can fix it. Exit code 1."""

    exit_code = 1

    def __init__(self, message: str, diagnostics: Sequence[Diagnostic] = ()) -> None:
        super().__init__(message)
        self.diagnostics = list(diagnostics)


class TaskFileError(UserError):
    """A task file has problems; ``diagnostics`` lists all of them."""


class PlanningError(UserError):
    """A segment cannot be planned."""


class PlanFileError(UserError):
    """A plan file is malformed, of an unknown version, or for another robot."""


class BackendError(UserError):
    """A robot backend refused or failed a command."""


class RobotModelError(UserError):
    """A robot model (URDF, SRDF, built-in description) cannot be loaded."""
