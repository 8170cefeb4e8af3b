"""Forward kinematics against the checks of shared/edo/FACTS.md §1.2."""

from __future__ import annotations

import numpy as np
import pytest

DEG = np.pi / 180


def test_home_puts_the_flange_990_mm_above_the_base(edo):
    pose = edo.frame_pose(np.zeros(6), "flange")
    assert pose.translation == pytest.approx([0.0, 0.0, 0.99], abs=1e-9)
    assert pose.rotation == pytest.approx(np.eye(3), abs=1e-9)


def test_shoulder_at_90_deg_reaches_forward(edo):
    q = np.array([0, 90, 0, 0, 0, 0]) * DEG
    assert edo.frame_pose(q, "flange").translation == pytest.approx([0.653, 0.0, 0.337], abs=1e-9)


def test_pyedo_waiting_position_points_the_tool_down(edo):
    q = np.array([0, 40, 50, 0, 90, 0]) * DEG
    pose = edo.frame_pose(q, "flange")
    assert pose.translation == pytest.approx([0.403, 0.0, 0.324], abs=1e-3)
    assert pose.rotation[:, 2] == pytest.approx([0, 0, -1], abs=1e-9)


def test_tool_frame_is_the_tcp_beyond_the_flange(edo):
    q = np.array([0, 40, 50, 0, 90, 0]) * DEG
    flange = edo.frame_pose(q, "flange")
    tool = edo.tool_pose(q)
    assert tool.translation - flange.translation == pytest.approx(0.06 * flange.rotation[:, 2])


def test_limits_are_the_controller_stroke_ends(edo):
    assert np.degrees(edo.upper) == pytest.approx([179, 99, 99, 179, 103.5, 179])
    assert np.degrees(edo.lower) == pytest.approx([-179, -99, -99, -179, -103.5, -179])
    assert np.degrees(edo.velocity_limits) == pytest.approx([22.8] * 3 + [33.6] * 3)
    assert np.degrees(edo.acceleration_limits) == pytest.approx([45.6] * 3 + [67.2] * 3)
