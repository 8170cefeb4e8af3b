"""Load a task file: strict YAML, ``extends`` resolution, schema validation.

``extends`` merges the parent's data under the child's: mappings merge key by key (recursively),
lists and plain values are replaced, and ``segments`` merge by ``id`` — a child segment with a
parent's id replaces that segment's fields it names; a new id is appended at the end.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from paci_cli.errors import Diagnostic, TaskFileError
from paci_cli.formats.common import ANGLE_SCALE_KEY
from paci_cli.formats.diagnose import diagnostics_from_validation, locate
from paci_cli.formats.yaml_loader import LocDict, LocList, Mark, YamlLoadError, load_yaml_file
from paci_cli.spec.task import Task

MAX_EXTENDS_DEPTH = 16


@dataclass
class LoadedTask:
    """A validated task with the source map needed to locate later problems.

    Attributes:
        task: the validated, merged task (angles in radians).
        path: the file that was loaded.
        display: its name as the user gave it.
        data: the merged source data; ``locate(data, loc)`` gives ``file:line:col``.
        chain: (display name, path) of the file and of the files it extends, child first.
    """

    task: Task
    path: Path
    display: str
    data: LocDict
    chain: list[tuple[str, Path]] = field(default_factory=list)

    def mark(self, *loc: str | int, key: bool = False) -> Mark:
        """Position of the value (or key) at ``loc``; the nearest enclosing one if absent."""
        found = locate(self.data, loc, key_mark=key).mark
        return found if found is not None else Mark(self.display, 1, 1)

    def base_dir(self, *loc: str | int) -> Path:
        """Folder that a relative path written at ``loc`` resolves from."""
        return Path(self.mark(*loc).file).parent

    def diagnostic(
        self,
        loc: tuple[str | int, ...],
        code: str,
        message: str,
        hint: str | None = None,
        key: bool = False,
    ) -> Diagnostic:
        """A diagnostic located at ``loc``."""
        m = self.mark(*loc, key=key)
        return Diagnostic(m.file, m.line, m.col, code, message, hint)


def _copy_entry(out: LocDict, source: LocDict, key: Any) -> None:
    out[key] = source[key]
    out.key_marks[key] = source.key_marks[key]
    out.value_marks[key] = source.value_marks[key]


def _merge_mappings(parent: LocDict, child: LocDict) -> LocDict:
    out = LocDict(child.mark)
    for key in parent:
        _copy_entry(out, parent, key)
    for key in child:
        if key in out and isinstance(out[key], LocDict) and isinstance(child[key], LocDict):
            merged = _merge_mappings(out[key], child[key])
            out[key] = merged
            out.key_marks[key] = child.key_marks[key]
            out.value_marks[key] = child.value_marks[key]
        else:
            _copy_entry(out, child, key)
    return out


def _merge_segments(parent: Any, child: Any) -> Any:
    if not (isinstance(parent, LocList) and isinstance(child, LocList)):
        return child
    out = LocList(child.mark)
    index: dict[Any, int] = {}
    for item, mark in zip(parent, parent.item_marks, strict=True):
        if isinstance(item, LocDict) and isinstance(item.get("id"), str):
            index[item["id"]] = len(out)
        out.append(item)
        out.item_marks.append(mark)
    for item, mark in zip(child, child.item_marks, strict=True):
        key = item.get("id") if isinstance(item, LocDict) else None
        if not isinstance(key, str):  # not an id (the schema check reports it)
            key = None
        if key is not None and key in index:
            base = out[index[key]]
            merged = LocDict(item.mark)
            for k in base:
                _copy_entry(merged, base, k)
            for k in item:
                _copy_entry(merged, item, k)
            out[index[key]] = merged
            out.item_marks[index[key]] = mark
        else:
            if key is not None:
                index[key] = len(out)
            out.append(item)
            out.item_marks.append(mark)
    return out


def merge_task_data(parent: LocDict, child: LocDict) -> LocDict:
    """Merge a child task's data over its parent's (see the module doc)."""
    out = _merge_mappings(parent, _without(child, ("extends", "segments")))
    if "segments" in child:
        out["segments"] = _merge_segments(parent.get("segments"), child["segments"])
        out.key_marks["segments"] = child.key_marks["segments"]
        out.value_marks["segments"] = child.value_marks["segments"]
    out.pop("extends", None)
    return out


def _without(data: LocDict, keys: tuple[str, ...]) -> LocDict:
    out = LocDict(data.mark)
    for key in data:
        if key not in keys:
            _copy_entry(out, data, key)
    return out


def _angles(data: LocDict) -> Any:
    units = data.get("units")
    return units.get("angles", "rad") if isinstance(units, dict) else "rad"


def _file_problem(display: str, code: str, message: str) -> TaskFileError:
    return TaskFileError(message, [Diagnostic(display, 0, 0, code, message)])


def load_task_data(
    path: Path, display: str, _stack: tuple[Path, ...] = ()
) -> tuple[LocDict, list[tuple[str, Path]]]:
    """Read a task file and everything it extends; return the merged data and the file chain.

    Raises:
        TaskFileError: with every problem found in the YAML or the ``extends`` chain.
    """
    try:
        data = load_yaml_file(path, display)
    except YamlLoadError as exc:
        raise TaskFileError(f"{display}: invalid YAML", exc.diagnostics) from None
    if not isinstance(data, LocDict):
        mark = data.mark if isinstance(data, LocList) else Mark(display, 1, 1)
        what = "empty" if data is None else "not a mapping"
        raise TaskFileError(
            f"{display}: not a task",
            [
                Diagnostic(
                    display,
                    mark.line,
                    mark.col,
                    "not-a-mapping",
                    f"the document is {what}; a task file is a mapping of fields",
                    "start from examples/customization_a.yaml",
                )
            ],
        )
    parent_name = data.get("extends")
    if parent_name is None:
        return data, [(display, path)]
    mark = data.value_marks["extends"]
    if not isinstance(parent_name, str) or not parent_name or "\x00" in parent_name:
        raise TaskFileError(
            "bad extends",
            [Diagnostic(display, mark.line, mark.col, "type", "extends: expected a file path")],
        )
    try:
        parent_path = (path.parent / parent_name).resolve()
    except (OSError, RuntimeError) as exc:  # a symlink loop, a name too long
        raise TaskFileError(
            "bad extends",
            [Diagnostic(display, mark.line, mark.col, "file-not-found", f"extends: {exc}")],
        ) from None
    parent_display = os.path.normpath(os.path.join(os.path.dirname(display), parent_name))
    stack = (*_stack, path.resolve())
    if parent_path in stack or len(stack) > MAX_EXTENDS_DEPTH:
        raise TaskFileError(
            "extends cycle",
            [
                Diagnostic(
                    display,
                    mark.line,
                    mark.col,
                    "extends-cycle",
                    f"'{parent_name}' extends back to this file (a cycle)",
                    "a task file may extend another, never itself through a chain",
                )
            ],
        )
    if parent_path.exists() and not parent_path.is_file():
        raise TaskFileError(
            "bad parent",
            [
                Diagnostic(
                    display,
                    mark.line,
                    mark.col,
                    "file-not-found",
                    f"extends: '{parent_name}' is not a regular file",
                    "name another task file",
                )
            ],
        )
    if not parent_path.is_file():
        raise TaskFileError(
            "missing parent",
            [
                Diagnostic(
                    display,
                    mark.line,
                    mark.col,
                    "file-not-found",
                    f"extends: no such file '{parent_name}'",
                    f"paths resolve from the folder of the file that names them: {parent_display}",
                )
            ],
        )
    parent, chain = load_task_data(parent_path, parent_display, stack)
    if "units" in data and _angles(data) != _angles(parent):
        um = data.value_marks["units"]
        raise TaskFileError(
            "units mismatch",
            [
                Diagnostic(
                    display,
                    um.line,
                    um.col,
                    "units-mismatch",
                    f"angles are in {_angles(data)} here but in {_angles(parent)} in "
                    f"'{parent_display}'",
                    "a task file uses the angle unit of the file it extends; drop `units:`",
                )
            ],
        )
    return merge_task_data(parent, data), [(display, path), *chain]


def validate_task_data(data: LocDict, display: str) -> Task:
    """Validate merged data against the Task model.

    Raises:
        TaskFileError: with a diagnostic for every schema problem.
    """
    scale = 3.141592653589793 / 180.0 if _angles(data) == "deg" else 1.0
    try:
        return Task.model_validate(data, context={ANGLE_SCALE_KEY: scale})
    except ValidationError as exc:
        diagnostics = diagnostics_from_validation(exc, data, display, Task)
        raise TaskFileError(f"{display}: {len(diagnostics)} problem(s)", diagnostics) from None


def load_task(path: Path, display: str | None = None) -> LoadedTask:
    """Load, merge and schema-validate a task file (no semantic checks)."""
    name = display if display is not None else str(path)
    data, chain = load_task_data(path, name)
    task = validate_task_data(data, name)
    return LoadedTask(task=task, path=path, display=name, data=data, chain=chain)
