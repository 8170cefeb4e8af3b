"""The gripper width is carried through every segment: each open/close starts where the last
one left it, and lasts |change| / speed."""

from __future__ import annotations

import pytest

from tests.run.helpers import example_plan


def test_customization_a_tool_operations_start_from_the_width_the_last_one_left():
    plan, _ = example_plan()
    speed = plan.robot.gripper.speed
    tools = [(s.id, s.tool, s.nominal_duration) for s in plan.segments if s.kind == "tool"]
    moves = [(sid, t.width_before, t.width_after) for sid, t, _ in tools if t.action != "wait"]
    assert moves == [
        ("grip-A", 0.08, 0.028),
        ("release-C", 0.028, 0.06),
        ("grip-sub", 0.06, 0.028),
        ("release-B", 0.028, 0.06),
    ]
    for _, tool, duration in tools:
        if tool.action != "wait":
            expected = abs(tool.width_after - tool.width_before) / speed
            assert duration == pytest.approx(expected, abs=plan.segments[0].trajectory.step)
