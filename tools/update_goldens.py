"""Rewrite tests/corpus/invalid/*.expected from what `paci validate` reports now.

Run it (``make goldens``) after a deliberate change of a diagnostic, then read the diff: the
expected files are the contract of the error interface and are never edited by hand.
"""

from __future__ import annotations

import os
from pathlib import Path

from paci_cli.api import validate_task_file

CORPUS = Path(__file__).resolve().parent.parent / "tests" / "corpus" / "invalid"


def expected_text(name: str) -> str:
    """The diagnostics of one corpus file, as `paci validate` prints them (cwd = corpus)."""
    report = validate_task_file(Path(name), name)
    return "".join(d.format_text() + "\n" for d in report.diagnostics)


def main() -> None:
    os.chdir(CORPUS)
    for path in sorted(Path(".").glob("*.yaml")):
        Path(path.with_suffix(".expected")).write_text(expected_text(path.name), encoding="utf-8")
        print(path.with_suffix(".expected"))


if __name__ == "__main__":
    main()
