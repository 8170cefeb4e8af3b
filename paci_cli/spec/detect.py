"""Tell task files from other YAML (CI workflows, pre-commit configs) for ``--only-tasks``."""

from __future__ import annotations

import re
from pathlib import Path

from paci_cli.formats.yaml_loader import YamlLoadError, load_yaml_file

TASK_KEYS = ("segments", "extends")
"""Top-level keys only a task file has (a derived task may omit ``segments``)."""

_TASK_KEY_LINE = re.compile(r"^(segments|extends)\s*:", re.MULTILINE)


def looks_like_task(path: Path) -> bool:
    """True when ``path`` holds a task file: a top-level ``segments`` or ``extends`` key.

    A file paci's strict loader refuses (bad YAML, tags, duplicate keys) counts as a task
    file when one of its lines starts with such a key, so that a broken task file is
    reported rather than skipped; an unreadable file counts as one too.
    """
    try:
        data = load_yaml_file(path, str(path))
    except YamlLoadError:
        try:
            text = path.read_text(encoding="utf-8", errors="replace")
        except OSError:
            return True
        return _TASK_KEY_LINE.search(text) is not None
    except OSError:
        return True
    return isinstance(data, dict) and any(key in data for key in TASK_KEYS)
