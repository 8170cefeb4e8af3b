"""Plan files: canonical JSON, integrity hash, atomic writes, validated reads, staleness.

A plan is portable: a built-in robot's description names its folder as ``paci:robots/NAME``
instead of the absolute path of this installation, so a plan compiled on one machine runs on
another. Reading checks the JSON, the format and version, the schema, the seal, and then the
plan's meaning (:mod:`paci_cli.plan.checks`).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from paci_cli.errors import Diagnostic, PlanFileError
from paci_cli.io import InputError, atomic_write_text, read_bytes_bounded
from paci_cli.plan.canonical import dumps_plan
from paci_cli.plan.checks import PlanInvalid, validate_plan
from paci_cli.plan.model import PLAN_FORMAT, PLAN_VERSION, Plan, TrajectoryRef

MAX_PLAN_BYTES = 64 << 20
"""Largest plan file paci reads [bytes]."""
BUILTIN_PREFIX = "paci:robots/"
"""How a plan names the folder of a built-in robot (instead of an installation's path)."""


def _canonical(data: dict[str, Any]) -> str:
    return dumps_plan(data)  # json.dumps(data, sort_keys=True, separators=(",", ":")), faster


def content_hash(data: dict[str, Any]) -> str:
    """sha256 of a plan's JSON data with its ``content_sha256`` left out."""
    body = {k: v for k, v in data.items() if k != "content_sha256"}
    return hashlib.sha256(_canonical(body).encode()).hexdigest()


def _robots_dir() -> Path:
    from paci_cli.robots import ROBOTS_DIR

    return ROBOTS_DIR.resolve()


def _portable(data: dict[str, Any]) -> dict[str, Any]:
    """The plan data with a built-in robot's folder named ``paci:robots/NAME``."""
    description = data.get("robot", {}).get("description", {})
    base = description.get("base_dir")
    if not isinstance(base, str) or base.startswith(BUILTIN_PREFIX):
        return data
    try:
        relative = Path(base).resolve().relative_to(_robots_dir())
    except ValueError:
        return data  # a user's URDF robot: its folder stays as it is
    robot = {
        **data["robot"],
        "description": {**description, "base_dir": BUILTIN_PREFIX + relative.as_posix()},
    }
    return {**data, "robot": robot}


def _localized(data: dict[str, Any]) -> dict[str, Any]:
    """The plan data with ``paci:robots/NAME`` resolved in this installation."""
    robot = data.get("robot")
    description = robot.get("description") if isinstance(robot, dict) else None
    base = description.get("base_dir") if isinstance(description, dict) else None
    if not isinstance(base, str):
        return data
    if not base.startswith(BUILTIN_PREFIX):
        # a plan from before portable names: another installation's built-in robot folder
        parts = Path(base).parts
        if len(parts) < 3 or parts[-3:-1] != ("paci_cli", "robots") or Path(base).is_dir():
            return data
        base = BUILTIN_PREFIX + parts[-1]
    name = base[len(BUILTIN_PREFIX) :]
    folder = _robots_dir() / name
    if not name or "/" in name or ".." in name or not folder.is_dir():
        return data
    assert isinstance(robot, dict) and isinstance(description, dict)
    return {**data, "robot": {**robot, "description": {**description, "base_dir": str(folder)}}}


_HASH_KEY = "content_sha256"


_NO_TRAJECTORIES: Any = {
    "segments": {"__all__": {"trajectory": True, "candidates": {"__all__": {"trajectory"}}}}
}


def _trajectory_data(trajectory: TrajectoryRef | None) -> dict[str, Any] | None:
    """A trajectory's JSON data, sharing its lists (floats already: nothing to convert)."""
    if trajectory is None:
        return None
    return {name: getattr(trajectory, name) for name in TrajectoryRef.model_fields}


def _plan_data(plan: Plan) -> dict[str, Any]:
    """``plan.model_dump(mode="json")`` without copying the trajectories' numbers."""
    data = plan.model_dump(mode="json", exclude=_NO_TRAJECTORIES)
    for segment, dumped in zip(plan.segments, data["segments"], strict=True):
        dumped["trajectory"] = _trajectory_data(segment.trajectory)
        for candidate, out in zip(segment.candidates, dumped["candidates"], strict=True):
            out["trajectory"] = _trajectory_data(candidate.trajectory)
    return data


def _sealed_text(plan: Plan) -> tuple[str, str]:
    """The plan file's text and its ``content_sha256``, from one canonical serialisation.

    The key ``content_sha256`` sorts before every other top-level key, so the file is the
    canonical body with that one entry spliced in at the front: the same bytes as
    serialising the sealed data again.
    """
    data = _portable(_plan_data(plan))
    data.pop(_HASH_KEY, None)
    body = _canonical(data)
    digest = hashlib.sha256(body.encode()).hexdigest()
    if not data or min(data) < _HASH_KEY:  # pragma: no cover - the Plan model's keys sort after
        data[_HASH_KEY] = digest
        return _canonical(data) + "\n", digest
    return f'{{"{_HASH_KEY}":"{digest}",{body[1:]}\n', digest


def seal(plan: Plan) -> Plan:
    """Return the plan with its ``content_sha256`` filled in (over its portable form)."""
    return plan.model_copy(update={_HASH_KEY: _sealed_text(plan)[1]})


def write_plan(plan: Plan, path: Path) -> Plan:
    """Write a sealed, portable plan atomically (a reader never sees a partial file).

    Returns:
        The plan with its ``content_sha256`` filled in (what :func:`seal` returns).
    """
    text, digest = _sealed_text(plan)
    atomic_write_text(path, text)
    return plan.model_copy(update={_HASH_KEY: digest})


def _problem(
    display: str, message: str, hint: str | None = None, code: str = "plan-file"
) -> PlanFileError:
    return PlanFileError(message, [Diagnostic(display, 0, 0, code, message, hint)])


def _load_json(path: Path, name: str) -> Any:
    try:
        raw = read_bytes_bounded(path, MAX_PLAN_BYTES)
    except InputError as exc:
        message = f"no such file: {name}" if exc.reason == "no such file" else f"{name}: {exc}"
        raise PlanFileError(message, [Diagnostic(name, 0, 0, exc.code, message)]) from None
    try:
        return json.loads(raw.decode("utf-8-sig"))
    except UnicodeDecodeError:
        raise _problem(
            name, "not a JSON plan file (not UTF-8 text)", "compile one with `paci compile`"
        ) from None
    except json.JSONDecodeError as exc:
        message = f"not a JSON plan file (line {exc.lineno}, column {exc.colno}: {exc.msg})"
        raise _problem(name, message, "compile one with `paci compile`") from None
    except (ValueError, RecursionError) as exc:  # integers too long, nesting too deep
        raise _problem(
            name, f"not a plan paci reads ({str(exc)[:80]})", "compile one with `paci compile`"
        ) from None


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 20 else text[:20] + "..."


_LAST: dict[tuple[object, ...], Plan] = {}
"""The last plan read, by file identity (a command that checks a plan, then runs it, reads once)."""


def _identity(path: Path, name: str) -> tuple[object, ...] | None:
    try:
        info = path.stat()
    except (OSError, ValueError):
        return None
    return (str(path.resolve()), name, info.st_ino, info.st_size, info.st_mtime_ns)


def read_plan(path: Path, display: str | None = None) -> Plan:
    """Read and check a plan file: JSON, format, version, schema, integrity and meaning.

    Raises:
        PlanFileError: with a diagnostic that says what is wrong.
    """
    name = display if display is not None else str(path)
    key = _identity(path, name)
    if key is not None and key in _LAST:
        return _LAST[key]
    plan = _read_plan(path, name)
    if key is not None:
        _LAST.clear()
        _LAST[key] = plan
    return plan


def _read_plan(path: Path, name: str) -> Plan:
    data = _load_json(path, name)
    if not isinstance(data, dict) or data.get("format") != PLAN_FORMAT:
        raise _problem(
            name, "not a paci plan (no `format: paci-plan`)", "compile one with `paci compile`"
        )
    if data.get("version") != PLAN_VERSION:
        raise _problem(
            name,
            f"plan format version {_short(data.get('version'))} is not supported (this paci "
            f"reads {PLAN_VERSION})",
            "recompile the task with this paci",
        )
    try:
        plan = Plan.model_validate(_localized(data))
    except ValidationError as exc:
        first = exc.errors(include_url=False)[0]
        where = ".".join(str(p) for p in first["loc"])
        raise _problem(
            name, f"invalid plan: {where}: {first['msg']}", "recompile the task"
        ) from None
    if content_hash(data) != plan.content_sha256:
        raise _problem(
            name,
            "the plan's content does not match its content_sha256: it was modified after compiling",
            "recompile the task instead of editing the plan",
        )
    try:
        validate_plan(plan)
    except PlanInvalid as exc:
        raise _problem(
            name,
            f"invalid plan: {exc}",
            "recompile the task; a plan must keep the robot's limits and the safety distances",
            "plan-invalid",
        ) from None
    return plan


def check_robot(plan: Plan, name: str, sha256: str, display: str) -> None:
    """Refuse a plan compiled for another robot model (or another version of it)."""
    if plan.robot.name != name or plan.robot.sha256 != sha256:
        raise _problem(
            display,
            f"the plan is for robot '{plan.robot.name}' ({plan.robot.sha256[:12]}), not "
            f"'{name}' ({sha256[:12]})",
            "recompile the task for this robot",
        )


def task_digest(files: list[str]) -> str | None:
    """The sha256 a compile records for a task and the files it extends (``None``: missing).

    ``files`` are the names the plan records (as given on the compile's command line,
    relative to its working folder).
    """
    digest = hashlib.sha256()
    for display in files:
        try:
            data = read_bytes_bounded(Path(display), 1 << 20)
        except InputError:
            return None
        digest.update(display.encode() + b"\0")
        digest.update(data)
    return digest.hexdigest()


def check_fresh(plan: Plan, display: str, allow_stale: bool = False) -> None:
    """Refuse a stale plan: its task file (when present) changed since the plan was compiled.

    Args:
        plan: the plan.
        display: the plan file's name, for the message.
        allow_stale: accept a stale plan anyway (``--allow-stale``).

    Raises:
        PlanFileError: the task file (or a file it extends) differs from the compiled one.
    """
    if allow_stale or not plan.task.files:
        return
    current = task_digest(plan.task.files)
    if current is None or current == plan.task.sha256:
        return
    raise _problem(
        display,
        f"the plan is stale: {plan.task.path} (or a file it extends) changed after the plan "
        "was compiled",
        f"recompile it (`paci compile {plan.task.path} -o {display}`), or pass --allow-stale "
        "to run the old plan anyway",
        "stale-plan",
    )


def check_plan_file_fresh(path: Path, allow_stale: bool = False) -> None:
    """Read a plan file and refuse it when stale (see :func:`check_fresh`); the CLI's check."""
    if not allow_stale:
        check_fresh(read_plan(path, str(path)), str(path))
