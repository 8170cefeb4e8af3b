"""The JSON Schemas of paci's files: task, occupancy volumes, compiled plan, run summary.

The committed copies live in ``schemas/`` (``make schemas``); a test keeps them current, so an
editor's schema (``# yaml-language-server: $schema=…``) always matches what paci reads.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any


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


def file_schemas() -> dict[str, dict[str, Any]]:
    """The JSON Schema of every file paci reads or writes, by file name."""
    from pydantic import TypeAdapter

    from paci_cli.human.occupancy import VolumeFile
    from paci_cli.human.sources.mapping import mapping_schema
    from paci_cli.plan.model import Plan
    from paci_cli.results.summary import RunSummary

    draft = "https://json-schema.org/draft/2020-12/schema"
    return {
        "task.schema.json": task_schema(),
        "volumes.schema.json": {
            "$schema": draft,
            **TypeAdapter(VolumeFile).json_schema(),
            "title": "paci occupancy volumes",
        },
        "plan.schema.json": {
            "$schema": draft,
            **Plan.model_json_schema(),
            "title": "paci compiled plan",
            "description": "What paci compile writes (docs/plan-format.md).",
        },
        "run-summary.schema.json": {
            "$schema": draft,
            **RunSummary.model_json_schema(by_alias=True),
            "title": "paci run summary",
            "description": "summary.json of a run directory (docs/online.md).",
        },
        "sensing-map.schema.json": mapping_schema(),
    }


def write_schemas(folder: Path) -> list[Path]:
    """Write the JSON Schemas of paci's files (task, volumes, plan, run summary) into ``folder``."""
    from paci_cli.io import atomic_write_text

    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name, schema in file_schemas().items():
        target = folder / name
        atomic_write_text(target, json.dumps(schema, indent=2, sort_keys=True) + "\n")
        written.append(target)
    return written
