"""Rewrite docs/diagnostics.md from the code catalogue in paci_cli/errors.py (make schemas)."""

from __future__ import annotations

from pathlib import Path

from paci_cli.errors import CODES

DOC = Path(__file__).resolve().parent.parent / "docs" / "diagnostics.md"

HEADER = """# Diagnostic codes

Every problem paci reports in an input file has the form

```
file:line:col: error[code]: message
    hint: how to fix it
```

`line:col` are 1-based and point at the key or value concerned (for a missing field: at the
mapping that lacks it). For a problem inside a file named by `extends`, the position is in
that file. A problem with no position (a missing file, a plan file) shows the file alone. The
codes below are stable: scripts and CI may match on them.

| code | meaning |
|---|---|
"""

FOOTER = """
The invalid corpus in `tests/corpus/invalid/` shows one file per mistake with the exact
diagnostics it produces (`*.expected`). This page is generated: `make schemas`.
"""


def main() -> None:
    rows = "".join(f"| `{code}` | {meaning} |\n" for code, meaning in CODES.items())
    DOC.write_text(HEADER + rows + FOOTER, encoding="utf-8")


if __name__ == "__main__":
    main()
