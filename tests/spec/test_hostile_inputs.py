"""The crash classes of issue 16, each refused with a located diagnostic instead of exit 3."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from paci_cli.api import validate_task_file
from paci_cli.cli.app import app
from paci_cli.human.trace import load_trace
from tests.conftest import EXAMPLES

SEEDS = Path(__file__).resolve().parent.parent / "fuzz" / "seeds"
runner = CliRunner()


def _codes(path: Path) -> list[tuple[int, str, str]]:
    report = validate_task_file(path)
    assert not report.ok
    return [(d.line, d.code, d.message) for d in report.diagnostics]


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("!!float x", "'x' is not a valid float"),
        ("!!int x", "'x' is not a valid int"),
        ("!!bool x", "'x' is not a valid bool"),
        ("1" * 5000, "is not a valid int"),
    ],
)
def test_tagged_and_oversized_scalars_are_located(tmp_path: Path, value: str, message: str) -> None:
    path = tmp_path / "t.yaml"
    path.write_text(f"version: 1\nname: x\nsegments: []\ndefaults:\n  planning_time: {value}\n")
    found = _codes(path)
    assert (5, "value") in [(line, code) for line, code, _ in found]
    assert any(message in m for _, _, m in found)


def test_a_list_as_segment_id_in_a_derived_task_is_a_type_error(tmp_path: Path) -> None:
    shutil.copy(EXAMPLES / "customization_a.yaml", tmp_path / "a.yaml")
    child = tmp_path / "b.yaml"
    child.write_text("version: 1\nname: b\nextends: a.yaml\nsegments:\n  - id: [transfer]\n")
    assert (5, "type") in [(line, code) for line, code, _ in _codes(child)]


@pytest.mark.parametrize("parent", ['"a\\0b"', "/dev/zero", "."])
def test_hostile_parent_names_are_located(tmp_path: Path, parent: str) -> None:
    child = tmp_path / "b.yaml"
    child.write_text(f"version: 1\nname: b\nextends: {parent}\nsegments: []\n")
    assert [line for line, _, _ in _codes(child)] == [3]


def _urdf_task(tmp_path: Path, urdf: bytes) -> Path:
    (tmp_path / "arm.urdf").write_bytes(urdf)
    shutil.copy(SEEDS / "arm_task.yaml", tmp_path / "task.yaml")
    return tmp_path / "task.yaml"


ARM = (SEEDS / "arm.urdf").read_text(encoding="utf-8")


@pytest.mark.parametrize(
    ("urdf", "message"),
    [
        (b"\xff\xfe<robot/>", "is not UTF-8 text"),
        (
            ARM.replace('lower="-1.5" upper="1.5"', 'lower="1.5" upper="-1.5"').encode(),
            "joint 'j2' has lower limit 1.5 above its upper limit -1.5",
        ),
        (ARM.replace('name="j3"', 'name="tool"').encode(), "2 frames are named 'tool'"),
        (ARM.replace('<link name="l3"/>', '<link name="l3"/><link name="l2"/>').encode(), ""),
    ],
    ids=["latin", "inverted", "joint-named-like-tool", "duplicate-link"],
)
def test_hostile_urdfs_are_robot_model_errors(tmp_path: Path, urdf: bytes, message: str) -> None:
    found = _codes(_urdf_task(tmp_path, urdf))
    assert [(line, code) for line, code, _ in found] == [(5, "robot-model")]
    assert message in found[0][2]


def test_a_urdf_that_is_a_device_is_not_read(tmp_path: Path) -> None:
    task = tmp_path / "task.yaml"
    text = (SEEDS / "arm_task.yaml").read_text(encoding="utf-8")
    task.write_text(text.replace("urdf: arm.urdf", "urdf: /dev/zero"), encoding="utf-8")
    assert [code for _, code, _ in _codes(task)] == ["file-not-found"]


def test_a_wrong_home_length_is_a_dof_error_not_a_crash(tmp_path: Path) -> None:
    task = tmp_path / "task.yaml"
    shutil.copy(SEEDS / "arm.urdf", tmp_path / "arm.urdf")
    text = (SEEDS / "arm_task.yaml").read_text(encoding="utf-8")
    text = text.replace("home: [0, 0, 0]", "home: [0, 0]")
    text = text.replace("goal: {joints: [0.5, 0.3, 0.4]}", "goal: {location: A}")
    task.write_text(text, encoding="utf-8")
    assert "dof" in [code for _, code, _ in _codes(task)]


def test_a_trace_with_a_utf8_bom_is_read(tmp_path: Path) -> None:
    path = tmp_path / "t.csv"
    path.write_bytes(b"\xef\xbb\xbf" + (SEEDS / "trace.csv").read_bytes())
    assert set(load_trace(path).parts) == {"torso", "forearm"}


@pytest.mark.parametrize(
    ("row", "column", "text"),
    [
        ("1e9,forearm,0.4,0,0.2,0.7,0,0.2,0.045,", 1, "is outside [0, 86400] s"),
        ("4.0,forearm,1e6,0,0.2,0.7,0,0.2,0.045,", 3, "x1: 1e+06 m is beyond 20 m"),
    ],
)
def test_trace_extents_and_durations_are_bounded(
    tmp_path: Path, row: str, column: int, text: str
) -> None:
    path = tmp_path / "t.csv"
    path.write_text((SEEDS / "trace.csv").read_text(encoding="utf-8") + row + "\n")
    result = runner.invoke(app, ["hov", "build", str(path), "-o", str(tmp_path / "v.yaml")])
    assert result.exit_code == 1
    assert f"{path}:9:{column}: error[trace-value]" in result.output and text in result.output
    assert not (tmp_path / "v.yaml").exists()


def test_hov_build_work_is_bounded_with_a_located_error(tmp_path: Path) -> None:
    out = tmp_path / "v.yaml"
    args = ["hov", "build", str(SEEDS / "trace.csv"), "-o", str(out), "--rate", "1e6"]
    result = runner.invoke(app, args)
    assert result.exit_code == 1 and f"{SEEDS / 'trace.csv'}: error[too-large]" in result.output
    assert not out.exists()


def test_hov_build_keeps_only_the_workspace(tmp_path: Path) -> None:
    path = tmp_path / "t.csv"
    header = (SEEDS / "trace.csv").read_text(encoding="utf-8").splitlines()[0]
    path.write_text(f"{header}\n0,arm,1.9,1.9,0,1.9,1.9,1.0,0.3,\n1,arm,1.9,1.9,0,1.9,1.9,1,0.3,\n")
    out = tmp_path / "v.yaml"
    assert runner.invoke(app, ["hov", "build", str(path), "-o", str(out)]).exit_code == 0
    assert runner.invoke(app, ["hov", "show", str(out)]).exit_code == 0


def test_volume_file_errors_point_at_the_field_not_the_kind(tmp_path: Path) -> None:
    path = tmp_path / "v.yaml"
    path.write_text(
        "version: 1\nkind: voxels\nvoxel: 0.04\norigin: [1.0e+308, 0, 0]\n"
        "thresholds: [0.1]\nvoxels: [[1, 1, 1, 0.5, 1]]\n"
    )
    result = runner.invoke(app, ["hov", "show", str(path)])
    assert result.exit_code == 1
    assert f"{path}:4:10: error[value]: origin[0]" in result.output


def test_a_location_beyond_any_arm_is_unreachable_not_a_crash(tmp_path: Path) -> None:
    text = (EXAMPLES / "customization_a.yaml").read_text(encoding="utf-8")
    path = tmp_path / "a.yaml"
    path.write_text(
        text.replace("A: {xyz: [0.30, -0.25, 0.03]", "A: {xyz: [0.30, -1.0e+308, 0.03]")
    )
    assert "unreachable" in [code for _, code, _ in _codes(path)]
