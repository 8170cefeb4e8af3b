"""Angle-unit mistakes get a located warning with the converted vector; right units get none."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from paci_cli.api import validate_task_file
from paci_cli.spec.units import looks_like_degrees, looks_like_radians
from tests.conftest import CORPUS, EXAMPLES, write

TASK = """\
version: 1
name: units
{units}scene:
  locations:
    A: {{xyz: [0.38, 0.1, 0.1], rpy: {rpy}}}
segments:
  - id: go
    plan: {{technique: user_defined, goal: {{joints: {joints}}}}}
    behavior: limited_time_stop
"""
DEG = "units: {angles: deg}\n"


def warnings(tmp_path, units, rpy, joints):
    path = write(tmp_path, "t.yaml", TASK.format(units=units, rpy=rpy, joints=joints))
    report = validate_task_file(path, "t.yaml", kinematics=False)
    return [d for d in report.diagnostics if d.code == "angle-units"], report


def test_radians_in_a_degrees_file_are_pointed_at_with_the_fix(tmp_path):
    found, report = warnings(tmp_path, DEG, "[3.14159, 0, 0]", "[0, 30, 60, 0, 60, 0]")
    assert report.ok  # a warning: the file still validates
    (w,) = found
    assert w.severity == "warning" and (w.file, w.line, w.col) == ("t.yaml", 6, 37)
    assert (
        w.message == "rpy [3.142, 0, 0] looks like radians, but this file's angles are in degrees"
    )
    assert w.hint.startswith("in degrees: [180, 0, 0];")


def test_joints_that_all_look_like_radians_in_a_degrees_file(tmp_path):
    found, _ = warnings(tmp_path, DEG, "[180, 0, 0]", "[0, 1.2, 0.5, 0, 1.0, 0]")
    (w,) = found
    assert w.line == 9 and w.message.startswith("joints [0, 1.2, 0.5, 0, 1, 0] looks like radians")
    assert "[0, 68.75, 28.65, 0, 57.3, 0]" in w.hint


def test_degrees_in_a_radians_file(tmp_path):
    found, _ = warnings(tmp_path, "", "[180, 0, 0]", "[0.5, 0.6, 0.8, 0, 0.9, 0]")
    (w,) = found
    assert w.line == 5 and "looks like degrees" in w.message and "28.6 turns" in w.message
    assert w.hint.startswith("in radians: [3.142, 0, 0];") and "units: {angles: deg}" in w.hint


def test_angles_in_their_own_unit_get_no_warning(tmp_path):
    assert warnings(tmp_path, DEG, "[180, 0, 21.5]", "[0, 30, 60, 0, 60, 0]")[0] == []
    assert warnings(tmp_path, "", "[3.14159, 0, 0]", "[0, 1.2, 0.5, 0, 1.0, 0]")[0] == []


@pytest.mark.parametrize(
    "path",
    [
        EXAMPLES / "customization_a.yaml",
        EXAMPLES / "customization_b.yaml",
        CORPUS / "valid" / "every_kind.yaml",
        CORPUS / "valid" / "minimal.yaml",
    ],
    ids=lambda p: p.name,
)
def test_the_shipped_tasks_raise_no_unit_warning(path):
    report = validate_task_file(path, kinematics=False)
    assert [d for d in report.diagnostics if d.code == "angle-units"] == []


angles_rad = st.lists(st.floats(-math.tau, math.tau, allow_nan=False), min_size=1, max_size=7)


@given(angles_rad)
def test_no_radian_vector_is_taken_for_degrees(values):
    assert not looks_like_degrees(values)


@given(st.lists(st.integers(-360, 360), min_size=1, max_size=7))
def test_whole_degrees_are_never_taken_for_radians(values):
    assert not looks_like_radians([float(v) for v in values])


@given(angles_rad.filter(lambda vs: any(abs(v - round(v)) > 1e-3 for v in vs)))
def test_every_fractional_vector_within_a_turn_looks_like_radians(values):
    assert looks_like_radians(values)
