"""No input file, however malformed, produces a traceback or an exit code other than 0 or 1."""

from __future__ import annotations

from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paci_cli.api import validate_task_file
from tests.conftest import EXAMPLES

SEED_TEXT = (EXAMPLES / "customization_a.yaml").read_text(encoding="utf-8")
LINES = SEED_TEXT.splitlines()


@st.composite
def mutated_task(draw) -> str:
    lines = list(LINES)
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(lines) - 1))
        action = draw(st.sampled_from(["delete", "duplicate", "garble", "swap_value"]))
        if action == "delete":
            del lines[i]
        elif action == "duplicate":
            lines.insert(i, lines[i])
        elif action == "garble":
            pos = draw(st.integers(0, max(0, len(lines[i]))))
            junk = draw(st.text(alphabet="{}[]:,-&*!'\"# 0.9xyz\t", max_size=4))
            lines[i] = lines[i][:pos] + junk + lines[i][pos:]
        else:
            value = draw(
                st.sampled_from(["", "null", "-1", ".nan", "1e400", "[]", "{}", "deg", "0"])
            )
            head = lines[i].split(":")[0]
            lines[i] = f"{head}: {value}"
        if not lines:
            break
    return "\n".join(lines) + "\n"


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(text=mutated_task())
def test_mutated_task_files_give_diagnostics_not_crashes(tmp_path: Path, text: str):
    path = tmp_path / "task.yaml"
    path.write_text(text, encoding="utf-8")
    report = validate_task_file(path, "task.yaml")
    for d in report.diagnostics:
        assert d.line >= 0 and d.code
        assert d.file in ("task.yaml",) or d.file.endswith(".yaml")


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(data=st.binary(max_size=300))
def test_arbitrary_bytes_give_diagnostics_not_crashes(tmp_path: Path, data: bytes):
    path = tmp_path / "task.yaml"
    path.write_bytes(data)
    report = validate_task_file(path, "task.yaml")
    assert not report.ok
