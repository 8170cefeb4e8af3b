"""The compiler: limits, collisions (checked independently), continuity, connections,
determinism and failure diagnostics."""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
import pytest

from paci_cli.compile.pipeline import CompileOptions, compile_loaded
from paci_cli.errors import PlanningError, TaskFileError
from paci_cli.kin.urdf import rewrite_capsules
from paci_cli.plan.model import Plan
from paci_cli.spec.load import load_task
from tests.conftest import CORPUS, EXAMPLES, write

BLOCKED = CORPUS / "compile" / "blocked.yaml"


@pytest.fixture(scope="module")
def plan_a_1khz() -> Plan:
    return compile_loaded(load_task(EXAMPLES / "customization_a.yaml"), CompileOptions(step=0.001))


@pytest.fixture(scope="module")
def plan_blocked_1khz() -> Plan:
    return compile_loaded(load_task(BLOCKED), CompileOptions(step=0.001))


class IndependentChecker:
    """Signed distances with coal over every non-adjacent pair, built from the URDF directly."""

    def __init__(self, plan: Plan):
        from paci_cli.robots import builtin_description

        description = builtin_description(plan.robot.name)
        text = description.path(description.urdf).read_text()
        xml, capsules = rewrite_capsules(text, "edo.urdf")
        self.model = pin.buildModelFromXML(xml)
        self.geometry = pin.buildGeomFromUrdfString(self.model, xml, pin.COLLISION)
        for obj in self.geometry.geometryObjects:
            if obj.name in capsules:
                obj.geometry = coal.Capsule(*capsules[obj.name])
        self.data = self.model.createData()
        self.gdata = self.geometry.createData()
        self.obstacles = []
        for o in plan.scene:
            shape = {
                "box": lambda d: coal.Box(*d),
                "cylinder": lambda d: coal.Cylinder(*d),
                "capsule": lambda d: coal.Capsule(*d),
                "sphere": lambda d: coal.Sphere(*d),
            }[o.kind](o.dims)
            x, y, z, w = o.quaternion
            rotation = pin.Quaternion(w, x, y, z).normalized().matrix()
            self.obstacles.append((shape, coal.Transform3s(rotation, np.array(o.translation))))
        parents = list(self.model.parents)
        objs = self.geometry.geometryObjects
        self.pairs = [
            (i, j)
            for i in range(len(objs))
            for j in range(i + 1, len(objs))
            if objs[i].parentJoint != objs[j].parentJoint
            and parents[objs[i].parentJoint] != objs[j].parentJoint
            and parents[objs[j].parentJoint] != objs[i].parentJoint
        ]

    def min_distance(self, q: np.ndarray) -> float:
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateGeometryPlacements(self.model, self.data, self.geometry, self.gdata)
        req, res = coal.DistanceRequest(), coal.DistanceResult()
        objs = self.geometry.geometryObjects
        tf = [coal.Transform3s(m.rotation, m.translation) for m in self.gdata.oMg]
        best = np.inf
        for i, j in self.pairs:
            res.clear()
            best = min(
                best, coal.distance(objs[i].geometry, tf[i], objs[j].geometry, tf[j], req, res)
            )
        for k, obj in enumerate(objs):
            if obj.parentJoint == 0:
                continue
            for shape, pose in self.obstacles:
                res.clear()
                best = min(best, coal.distance(obj.geometry, tf[k], shape, pose, req, res))
        return float(best)


@pytest.mark.parametrize("fixture", ["plan_a_1khz", "plan_blocked_1khz"])
def test_trajectories_keep_the_limits_at_1khz(fixture, request):
    plan: Plan = request.getfixturevalue(fixture)
    limits = plan.robot.limits
    for segment in plan.segments:
        tr = segment.trajectory
        q, qd, qdd = np.array(tr.q), np.array(tr.qd), np.array(tr.qdd)
        assert np.all(q >= np.array(limits.lower) - 1e-9) and np.all(
            q <= np.array(limits.upper) + 1e-9
        )
        scale_v = plan.robot.velocity_scale
        scale_a = plan.robot.acceleration_scale
        v = np.array(limits.velocity) * scale_v
        a = np.array(limits.acceleration) * scale_a
        assert np.max(np.abs(qd) / v) <= 1.01, segment.id
        assert np.max(np.abs(qdd) / a) <= 1.01, segment.id
        if len(q) > 1:  # finite differences agree: no hidden jumps between samples
            fd = np.diff(q, axis=0) / tr.step
            assert np.max(np.abs(fd) / v) <= 1.01, segment.id


def test_descents_keep_their_velocity_scale(plan_a_1khz):
    limits = np.array(plan_a_1khz.robot.limits.velocity)
    descend = next(s for s in plan_a_1khz.segments if s.id == "descend-A")
    assert np.max(np.abs(np.array(descend.trajectory.qd)) / (limits * 0.5)) <= 1.01


@pytest.mark.parametrize("fixture", ["plan_a_1khz", "plan_blocked_1khz"])
def test_trajectories_are_collision_free_at_dense_samples(fixture, request):
    plan: Plan = request.getfixturevalue(fixture)
    checker = IndependentChecker(plan)
    for segment in plan.segments:
        q = np.array(segment.trajectory.q)
        for sample in q[:: max(1, len(q) // 200)]:
            assert checker.min_distance(sample) > 0.0, segment.id


@pytest.mark.parametrize("fixture", ["plan_a_1khz", "plan_blocked_1khz"])
def test_segments_are_continuous_and_start_and_end_at_rest(fixture, request):
    plan: Plan = request.getfixturevalue(fixture)
    previous = np.array(plan.robot.home)
    for segment in plan.segments:
        tr = segment.trajectory
        assert np.allclose(tr.q[0], previous, atol=1e-9), segment.id
        assert np.allclose(tr.qd[0], 0) and np.allclose(tr.qd[-1], 0), segment.id
        assert np.allclose(np.diff(tr.t), tr.step)
        previous = np.array(tr.q[-1])


def test_blocked_segment_is_planned_around_and_shortened(plan_blocked_1khz):
    across = plan_blocked_1khz.segments[1]
    assert across.stats.planner == "RRTConnect"
    assert not across.stats.straight_line
    assert across.stats.path_length > across.stats.straight_length
    first = plan_blocked_1khz.segments[0]
    assert first.stats.straight_line and first.stats.planner is None


def test_same_seed_same_trajectories_other_seed_other_detour():
    loaded = load_task(BLOCKED)
    a = compile_loaded(loaded, CompileOptions(seed=7))
    b = compile_loaded(loaded, CompileOptions(seed=7))
    c = compile_loaded(loaded, CompileOptions(seed=8))
    assert [s.trajectory for s in a.segments] == [s.trajectory for s in b.segments]
    assert a.segments[1].trajectory != c.segments[1].trajectory


def test_tool_operations_last_width_change_over_finger_speed(plan_a_1khz):
    grip = next(s for s in plan_a_1khz.segments if s.id == "grip-A")
    assert grip.kind == "tool"
    assert grip.tool.width_before == pytest.approx(0.08)
    assert grip.tool.width_after == pytest.approx(0.028)
    assert grip.nominal_duration == pytest.approx((0.08 - 0.028) / 0.04, abs=0.002)
    wait = next(s for s in plan_a_1khz.segments if s.id == "inspect-pair")
    assert wait.tool.action == "wait" and wait.nominal_duration == 0.0
    q = np.array(grip.trajectory.q)
    assert np.ptp(q, axis=0).max() == 0.0  # the arm holds still


TWO_SEGMENTS = """version: 1
name: t
units: {{angles: deg}}
defaults: {{connection_behavior: unlimited_time_stop}}
segments:
  - id: first
    plan: {{technique: user_defined, goal: {{joints: [0, 30, 60, 0, 60, 0]}}}}
    behavior: limited_time_stop
  - id: second
    plan: {{technique: user_defined, start: {{joints: {start}}}, goal: {{joints: [40, 30, 60, 0, 60, 0]}}}}
    behavior: robot_trajectory_non_restrictive
"""


def test_a_start_away_from_the_previous_end_gets_exactly_one_connection(tmp_path):
    path = write(tmp_path, "t.yaml", TWO_SEGMENTS.format(start="[20, 30, 60, 0, 60, 0]"))
    plan = compile_loaded(load_task(path))
    assert [(s.id, s.kind) for s in plan.segments] == [
        ("first", "motion"),
        ("connect-second", "connection"),
        ("second", "motion"),
    ]
    connection = plan.segments[1]
    assert connection.behavior.kind == "unlimited_time_stop"
    assert np.allclose(connection.trajectory.q[-1], np.radians([20, 30, 60, 0, 60, 0]))
    assert [s.index for s in plan.segments] == [0, 1, 2]


def test_a_start_at_the_previous_end_gets_no_connection(tmp_path):
    path = write(tmp_path, "t.yaml", TWO_SEGMENTS.format(start="[0, 30, 60, 0, 60, 0]"))
    plan = compile_loaded(load_task(path))
    assert [s.kind for s in plan.segments] == ["motion", "motion"]


FAILING = """version: 1
name: t
units: {angles: deg}
scene:
  obstacles:
    - {name: table, kind: box, size: [1.2, 1.0, 0.04], pose: {xyz: [0.25, 0, -0.02]}}
    - {name: post, kind: cylinder, radius: 0.04, length: 0.5, pose: {xyz: [0.38, 0.0, 0.25]}}
  locations:
    L: {xyz: [0.38, -0.2, 0.05], rpy: [0, 180, -27.8]}
    R: {xyz: [0.38, 0.2, 0.05], rpy: [0, 180, 27.8]}
segments:
  - id: to-left
    plan: {technique: user_defined, goal: {joints: [-45, 55, 60, 0, 65, 0]}}
    behavior: limited_time_stop
  - id: hurried
    plan: {technique: user_defined, goal: {joints: [45, 55, 60, 0, 65, 0]}, planner: RRT, planning_budget: 5}
    behavior: limited_time_stop
  - id: above-left
    plan: {technique: user_defined, goal: {location: L}}
    behavior: limited_time_stop
  - id: through-the-post
    plan: {technique: relevant_trajectory, waypoints: [{location: R}]}
    behavior: robot_trajectory_restrictive
"""


def test_every_failing_segment_is_reported_at_its_position(tmp_path):
    path = write(tmp_path, "t.yaml", FAILING)
    with pytest.raises(PlanningError) as err:
        compile_loaded(load_task(path, "t.yaml"))
    diagnostics = err.value.diagnostics
    assert [(d.code, d.line) for d in diagnostics] == [("no-path", 16), ("line-collision", 22)]
    assert (
        "segment 'hurried': RRT found no collision-free path within its budget of 5 validity checks"
        in diagnostics[0].message
    )
    assert "post" in diagnostics[1].message


def test_an_invalid_task_is_not_compiled(tmp_path):
    path = write(tmp_path, "t.yaml", FAILING.replace("planner: RRT,", "planner: RTT,"))
    with pytest.raises(TaskFileError) as err:
        compile_loaded(load_task(path))
    assert err.value.diagnostics[0].code == "unknown-planner"


def test_every_kind_compiles_with_its_occupancy_candidates():
    plan = compile_loaded(load_task(CORPUS / "valid" / "every_kind.yaml"))
    around = next(s for s in plan.segments if s.id == "around")
    assert [c.threshold for c in around.candidates] == [0.5, None]
    assert sum(c.chosen for c in around.candidates) == 1


ACROSS_THE_AXIS = """version: 1
name: t
units: {angles: deg}
scene:
  locations:
    P: {xyz: [0.30, -0.05, 0.30], rpy: [0, 180, 0]}
    Q: {xyz: [-0.30, 0.05, 0.30], rpy: [0, 180, 0]}
segments:
  - id: to-p
    plan: {technique: user_defined, goal: {location: P}}
    behavior: limited_time_stop
  - id: across-the-axis
    plan: {technique: relevant_trajectory, waypoints: [{location: Q}]}
    behavior: robot_trajectory_restrictive
"""


def test_a_tool_line_through_the_unreachable_core_is_refused(tmp_path):
    path = write(tmp_path, "t.yaml", ACROSS_THE_AXIS)
    with pytest.raises(PlanningError) as err:
        compile_loaded(load_task(path, "t.yaml"))
    (diag,) = err.value.diagnostics
    assert (diag.code, diag.line) == ("line-unreachable", 13)
    assert "segment 'across-the-axis'" in diag.message
    # the same waypoint in joint interpolation is planned
    joint = ACROSS_THE_AXIS.replace(
        "waypoints: [{location: Q}]}", "waypoints: [{location: Q}], interpolation: joint}"
    )
    plan = compile_loaded(load_task(write(tmp_path, "j.yaml", joint)))
    assert len(plan.segments) == 2
