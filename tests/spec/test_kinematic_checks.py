"""Kinematic checks of validate: IK branches (shown, pinned, warned about), the planner's
clearance margin, unused locations, gripper directions, and derived tasks' own lines."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.kin.ik_edo import branch_of
from paci_cli.spec.load import load_task
from paci_cli.spec.validation import check_task
from tests.conftest import write

HEAD = """version: 1
name: t
units: {angles: deg}
robot: {model: edo}
scene:
  obstacles:
    - {name: table, kind: box, size: [1.2, 1.0, 0.04], pose: {xyz: [0.25, 0, -0.02]}}
  locations:
"""


def _check(tmp_path, locations: str, segments: str, name: str = "t.yaml"):
    path = write(tmp_path, name, HEAD + locations + "segments:\n" + segments)
    problems, resolution = check_task(load_task(path))
    problems = [p for p in problems if p.code not in OTHER_CHECKS]
    return [(p.line, p.severity, p.code) for p in problems], problems, resolution


OTHER_CHECKS = {"stopping-distance"}
"""Checks these tests are not about (tests/spec/test_hostile_inputs.py tests the stopping distance)."""


def _goal(location: str, extra: str = "") -> str:
    return (
        f"  - id: to-{location}\n"
        f"    plan: {{technique: user_defined, goal: {{location: {location}{extra}}}}}\n"
        "    behavior: limited_time_stop\n"
    )


# From home, rpy [180, 0, 0] here is nearest on the back branch: J1 = 146 deg, J2 = -52 deg.
FLIP = "    P: {xyz: [0.30, -0.20, 0.05], rpy: [180, 0, 0]}\n"


def test_a_nearest_solution_on_another_branch_with_a_long_swing_is_warned(tmp_path):
    found, problems, resolution = _check(tmp_path, FLIP, _goal("P"))
    assert found == [(12, "warning", "ik-branch")]
    assert "branch back/up/flip, the arm comes from front/up/noflip" in problems[0].message
    q = resolution.segments[0].end
    assert branch_of(q)["shoulder"] == "back" and np.degrees(q[0]) == pytest.approx(146.3, abs=0.1)


@pytest.mark.parametrize(
    "pin",
    [
        "    P: {xyz: [0.30, -0.20, 0.05], rpy: [180, 0, 0], branch: {shoulder: front}}\n",
        "    P: {xyz: [0.30, -0.20, 0.05], rpy: [180, 0, 0], near: [-30, 50, 70, 0, 60, 0]}\n",
    ],
    ids=["branch", "near"],
)
def test_a_location_can_pin_the_branch_by_flags_or_a_seed(tmp_path, pin):
    found, _, resolution = _check(tmp_path, pin, _goal("P"))
    assert found == []
    q = resolution.segments[0].end
    assert branch_of(q) == {"shoulder": "front", "elbow": "up", "wrist": "noflip"}
    assert np.degrees(q[0]) == pytest.approx(-33.7, abs=0.1)


def test_a_target_pin_overrides_the_location(tmp_path):
    pinned = "    P: {xyz: [0.30, -0.20, 0.05], rpy: [180, 0, 0], branch: {shoulder: front}}\n"
    found, _, resolution = _check(tmp_path, pinned, _goal("P", ", branch: {shoulder: back}"))
    assert found == []
    assert branch_of(resolution.segments[0].end)["shoulder"] == "back"


def test_a_branch_no_solution_has_is_an_error_naming_the_solutions(tmp_path):
    located = "    P: {xyz: [0.30, -0.20, 0.05], rpy: [180, 0, 0], branch: {elbow: down}}\n"
    found, problems, _ = _check(tmp_path, located, _goal("P"))
    assert found == [(9, "error", "ik-branch")]  # at the location's branch
    assert "on branch elbow down (solutions: back/up/flip, front/up/noflip)" in problems[0].message


def test_branch_flags_need_a_robot_with_named_branches(tmp_path):
    text = (HEAD + FLIP + "segments:\n" + _goal("P", ", branch: {shoulder: front}")).replace(
        "robot: {model: edo}", "robot: {model: ur5}"
    )
    problems, _ = check_task(load_task(write(tmp_path, "t.yaml", text)))
    assert ("ik-branch", "robot 'ur5' has no named IK branches") in [
        (p.code, p.message.split(": ", 1)[1]) for p in problems
    ]


def test_a_link_within_the_planning_margin_of_an_obstacle_is_warned(tmp_path):
    # the fingers end a few mm above the table top: closer than the 1 cm planning margin
    low = "    A: {xyz: [0.40, 0.10, 0.020], rpy: [0, 180, 0]}\n"
    found, problems, _ = _check(tmp_path, low, _goal("A"))
    assert found == [(12, "warning", "planning-margin")]
    assert (
        "within 1 cm (the clearance planned motions keep) of an obstacle: gripper with table"
        in (problems[0].message)
    )


def test_locations_no_segment_uses_are_checked_too(tmp_path):
    locations = (
        "    A: {xyz: [0.30, -0.25, 0.10], rpy: [0, 180, -39.8]}\n"
        "    FAR: {xyz: [0.90, 0.0, 0.10], rpy: [0, 180, 0]}\n"
        "    LOW: {xyz: [0.40, 0.10, 0.005], rpy: [0, 180, 0]}\n"
    )
    found, problems, _ = _check(tmp_path, locations, _goal("A"))
    assert found == [(10, "error", "unreachable"), (11, "error", "collision")]
    assert problems[0].message.startswith("location 'FAR' (used by no segment): no joint")


def test_open_must_widen_and_close_narrow(tmp_path):
    segments = "".join(
        f"  - id: {sid}\n"
        f"    plan: {{technique: tool_operation, action: {action}, width: {width}}}\n"
        "    behavior: robot_trajectory_restrictive\n"
        for sid, action, width in [
            ("grip", "close", 0.03),
            ("wider", "close", 0.05),
            ("release", "open", 0.06),
            ("narrower", "open", 0.04),
            ("again", "open", 0.04),
        ]
    )
    found, problems, _ = _check(
        tmp_path, "    A: {xyz: [0.40, 0.10, 0.10], rpy: [0, 180, 0]}\n", segments
    )
    assert found == [
        (15, "error", "gripper-direction"),
        (21, "error", "gripper-direction"),
        (24, "error", "gripper-direction"),
    ]
    assert problems[0].message == (
        "segment 'wider': close to 0.05 m does not narrow the gripper: it is 0.03 m wide after "
        "segment 'grip'"
    )


def test_a_derived_task_gets_kinematic_errors_at_its_own_lines(tmp_path):
    write(
        tmp_path,
        "parent.yaml",
        HEAD + "    A: {xyz: [0.30, -0.25, 0.10], rpy: [0, 180, -39.8]}\nsegments:\n" + _goal("A"),
    )
    child = write(
        tmp_path,
        "child.yaml",
        "version: 1\nname: child\nextends: parent.yaml\nunits: {angles: deg}\n"
        "scene:\n  locations:\n    A: {xyz: [0.90, -0.25, 0.10], rpy: [0, 180, -39.8]}\n",
    )
    problems, _ = check_task(load_task(child))
    assert [(p.file.endswith("child.yaml"), p.line, p.code) for p in problems] == [
        (True, 7, "unreachable")
    ]


@settings(max_examples=40, deadline=None)
@given(
    st.lists(
        st.tuples(st.sampled_from(["open", "close"]), st.integers(0, 80).map(lambda mm: mm / 1000)),
        min_size=1,
        max_size=6,
    )
)
def test_exactly_the_operations_that_move_the_wrong_way_or_not_at_all_are_flagged(
    tmp_path_factory, ops
):
    lines = ["version: 1", "name: g", "segments:"]
    for k, (action, width) in enumerate(ops):
        lines += [
            f"  - id: s{k}",
            f"    plan: {{technique: tool_operation, action: {action}, width: {width}}}",
            "    behavior: robot_trajectory_restrictive",
        ]
    path = write(tmp_path_factory.mktemp("g"), "g.yaml", "\n".join(lines) + "\n")
    problems, _ = check_task(load_task(path), kinematics=False)
    flagged = {p.message.split("'")[1] for p in problems if p.code == "gripper-direction"}
    expected, width_now = set(), 0.08
    for k, (action, width) in enumerate(ops):
        if (width <= width_now) if action == "open" else (width >= width_now):
            expected.add(f"s{k}")
        width_now = width
    assert flagged == expected


def test_a_numerical_ik_robot_is_warned_when_a_short_tool_move_swings_a_joint(tmp_path):
    import pinocchio as pin

    from paci_cli.kin.robot import load_robot
    from paci_cli.robots import builtin_description

    ur5 = load_robot(builtin_description("ur5"))
    start = np.radians([0, -90, 90, -90, -90, 170])
    # the same tool position turned 20 deg further about the tool axis: wrist 3 at 190 deg is
    # beyond its 180 deg limit, so the solution is at -170 deg, a 340 deg swing
    pose = ur5.tool_pose(np.radians([0, -90, 90, -90, -90, 190]))
    xyz = ", ".join(f"{v:.6f}" for v in pose.translation)
    rpy = ", ".join(f"{v:.6f}" for v in np.degrees(pin.rpy.matrixToRpy(pose.rotation)))
    text = f"""version: 1
name: t
units: {{angles: deg}}
robot: {{model: ur5}}
segments:
  - id: wrist-up
    plan: {{technique: user_defined, goal: {{joints: [0, -90, 90, -90, -90, 170]}}}}
    behavior: limited_time_stop
  - id: turn
    plan: {{technique: user_defined, goal: {{pose: {{xyz: [{xyz}], rpy: [{rpy}]}}}}}}
    behavior: limited_time_stop
"""
    problems, resolution = check_task(load_task(write(tmp_path, "t.yaml", text)))
    problems = [p for p in problems if p.code not in OTHER_CHECKS]
    assert [(p.line, p.severity, p.code) for p in problems] == [(10, "warning", "ik-branch")]
    assert "swings a joint 340 deg for a tool move of 0.000 m" in problems[0].message
    assert np.degrees(resolution.segments[1].end[5]) == pytest.approx(-170, abs=0.1)
    assert np.allclose(resolution.segments[0].end, start)


def test_a_near_seed_of_the_wrong_length_and_urdf_only_fields_on_a_builtin_are_located(tmp_path):
    near = "    P: {xyz: [0.30, -0.20, 0.05], rpy: [180, 0, 0], near: [0, 40, 50]}\n"
    found, problems, _ = _check(tmp_path, near, _goal("P"))
    assert found == [(9, "error", "dof")]
    assert "near has 3 joint values; robot 'edo' has 6 joints" in problems[0].message
    text = HEAD.replace("robot: {model: edo}", "robot: {model: edo, joints: [joint_1]}")
    text += "    A: {xyz: [0.3, 0, 0.1], rpy: [0, 180, 0]}\nsegments:\n" + _goal("A")
    problems, _ = check_task(load_task(write(tmp_path, "b.yaml", text)))
    assert [(p.line, p.code, p.message) for p in problems] == [
        (4, "robot-model", "robot.joints applies to URDF robots; built-in 'edo' has its own")
    ]


def test_a_derived_task_that_moves_an_obstacle_into_a_target_gets_the_error_at_the_obstacle(
    tmp_path,
):
    write(
        tmp_path,
        "parent.yaml",
        HEAD + "    A: {xyz: [0.30, -0.25, 0.10], rpy: [0, 180, -39.8]}\nsegments:\n" + _goal("A"),
    )
    child = write(
        tmp_path,
        "child.yaml",
        "version: 1\nname: child\nextends: parent.yaml\nunits: {angles: deg}\nscene:\n"
        "  obstacles:\n"
        "    - {name: table, kind: box, size: [1.2, 1.0, 0.04], pose: {xyz: [0.25, 0, 0.09]}}\n",
    )
    problems, _ = check_task(load_task(child))
    assert {(p.file.endswith("child.yaml"), p.line, p.code) for p in problems} == {
        (True, 7, "collision")
    }
    assert any(p.message.startswith("segment 'to-A' goal is in collision") for p in problems)
