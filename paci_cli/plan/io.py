"""Plan files: canonical JSON, integrity hash, atomic writes, validated reads."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from paci_cli.errors import Diagnostic, PlanFileError
from paci_cli.io import atomic_write_text
from paci_cli.plan.model import PLAN_FORMAT, PLAN_VERSION, Plan

MAX_PLAN_BYTES = 256 << 20


def _canonical(data: dict[str, Any]) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"))


def content_hash(data: dict[str, Any]) -> str:
    """sha256 of a plan's JSON data with its ``content_sha256`` left out."""
    body = {k: v for k, v in data.items() if k != "content_sha256"}
    return hashlib.sha256(_canonical(body).encode()).hexdigest()


def seal(plan: Plan) -> Plan:
    """Return the plan with its ``content_sha256`` filled in."""
    data = plan.model_dump(mode="json")
    return plan.model_copy(update={"content_sha256": content_hash(data)})


def write_plan(plan: Plan, path: Path) -> None:
    """Write a sealed plan atomically (a reader never sees a partial file)."""
    sealed = seal(plan)
    atomic_write_text(path, _canonical(sealed.model_dump(mode="json")) + "\n")


def _problem(display: str, message: str, hint: str | None = None) -> PlanFileError:
    return PlanFileError(message, [Diagnostic(display, 0, 0, "plan-file", message, hint)])


def read_plan(path: Path, display: str | None = None) -> Plan:
    """Read and check a plan file: JSON, format, version, schema and integrity.

    Raises:
        PlanFileError: with a diagnostic that says what is wrong.
    """
    name = display if display is not None else str(path)
    try:
        size = path.stat().st_size
    except OSError:
        raise PlanFileError(
            f"no such plan {name}",
            [Diagnostic(name, 0, 0, "file-not-found", f"no such file: {name}")],
        ) from None
    if size > MAX_PLAN_BYTES:
        raise _problem(name, f"the plan has {size} bytes; paci reads at most {MAX_PLAN_BYTES}")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise _problem(
            name, f"not a JSON plan file ({exc})", "compile one with `paci compile`"
        ) from None
    if not isinstance(data, dict) or data.get("format") != PLAN_FORMAT:
        raise _problem(
            name, "not a paci plan (no `format: paci-plan`)", "compile one with `paci compile`"
        )
    if data.get("version") != PLAN_VERSION:
        raise _problem(
            name,
            f"plan format version {data.get('version')!r} is not supported (this paci reads "
            f"{PLAN_VERSION})",
            "recompile the task with this paci",
        )
    try:
        plan = Plan.model_validate(data)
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
