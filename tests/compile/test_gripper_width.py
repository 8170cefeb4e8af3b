"""The gripper width is carried through every segment: each open/close starts where the last
one left it, and lasts |change| / speed."""

from __future__ import annotations

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from paci_cli.compile.pipeline import compile_loaded
from paci_cli.spec.load import load_task
from tests.conftest import write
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


def _task(steps: list[tuple[float, bool]]) -> str:
    """Tool operations to each width (opening or closing as the width requires), with a joint
    motion before those flagged."""
    lines = ["version: 1", "name: w", "segments:"]
    width = 0.08
    for k, (target, move_first) in enumerate(steps):
        if move_first:
            q = [0.1 * (k % 3), 0.2, 0.2, 0.0, 0.3, 0.0]
            lines += [
                f"  - id: move-{k}",
                f"    plan: {{technique: user_defined, goal: {{joints: {q}}}}}",
                "    behavior: limited_time_stop",
            ]
        action = "open" if target > width else "close"
        lines += [
            f"  - id: tool-{k}",
            f"    plan: {{technique: tool_operation, action: {action}, width: {target}}}",
            "    behavior: robot_trajectory_restrictive",
        ]
        width = target
    return "\n".join(lines) + "\n"


widths = st.integers(min_value=0, max_value=80).map(lambda mm: mm / 1000)


@settings(max_examples=15, deadline=None)
@given(st.lists(st.tuples(widths, st.booleans()), min_size=1, max_size=5))
def test_every_open_and_close_starts_where_the_previous_one_left_the_gripper(
    tmp_path_factory, steps
):
    previous, kept = 0.08, []
    for width, move in steps:  # an operation must change the width
        if abs(width - previous) > 1e-9:
            kept.append((width, move))
            previous = width
    assume(kept)
    path = write(tmp_path_factory.mktemp("w"), "w.yaml", _task(kept))
    plan = compile_loaded(load_task(path))
    tools = [s for s in plan.segments if s.kind == "tool"]
    before = [0.08] + [w for w, _ in kept[:-1]]
    assert [s.tool.width_before for s in tools] == pytest.approx(before)
    assert [s.tool.width_after for s in tools] == pytest.approx([w for w, _ in kept])
    for s in tools:
        change = abs(s.tool.width_after - s.tool.width_before)
        assert s.nominal_duration == pytest.approx(change / plan.robot.gripper.speed, abs=0.011)
