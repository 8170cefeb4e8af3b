"""Any URDF robot: meshes found on the search path, planning groups, grippers and mimic joints,
refusals, and the shipped Panda and UR5 tasks run end to end."""

from __future__ import annotations

import shutil
from pathlib import Path

import coal
import numpy as np
import pytest

from paci_cli.errors import RobotModelError
from paci_cli.kin.collision import CollisionWorld
from paci_cli.kin.robot import RobotModel, load_robot
from paci_cli.kin.urdf import PACKAGE_PATH_ENV
from paci_cli.robots import (
    ROBOTS_DIR,
    GripperDescription,
    RobotDescription,
    builtin_description,
    builtin_robots,
)
from paci_cli.spec.load import load_task
from paci_cli.spec.validation import check_task
from tests.conftest import EXAMPLES, write

PANDA = ROBOTS_DIR / "panda"
PANDA_ARM = [f"panda_joint{i}" for i in range(1, 8)]
PANDA_HAND = GripperDescription(
    min_width=0.0, max_width=0.08, speed=0.05, joints=["panda_finger_joint1"], joint_per_width=0.5
)


@pytest.fixture(autouse=True)
def _no_search_variables(monkeypatch):
    monkeypatch.delenv(PACKAGE_PATH_ENV, raising=False)
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)


def _panda(urdf: Path, **changes) -> RobotDescription:
    fields = dict(
        name="panda-by-path",
        urdf=str(urdf),
        srdf=str(PANDA / "panda.srdf"),
        tool_frame="panda_hand_tcp",
        acceleration_limits=[10.0] * 7,
        gripper=PANDA_HAND,
    )
    return RobotDescription(**{**fields, **changes})


@pytest.mark.parametrize("summary", builtin_robots(), ids=lambda s: s.name)
def test_each_builtin_robot_lists_the_joints_and_gripper_its_model_has(summary):
    robot = load_robot(builtin_description(summary.name))
    assert summary.joint_names == robot.joint_names
    assert len(summary.home) == robot.nq
    assert summary.gripper == robot.gripper
    assert not CollisionWorld(robot, []).in_collision(robot.home)


def test_the_example_robot_data_panda_loads_by_path_with_no_environment_variable():
    robot = RobotModel(_panda(PANDA / "panda.urdf"))
    assert robot.joint_names == PANDA_ARM  # the fingers are the gripper's, not planning joints
    assert len(robot.meshes) == 9 and all(m.is_file() for m in robot.meshes)


def test_the_fingers_follow_the_width_and_the_mimic_finger_follows_its_leader():
    robot = RobotModel(_panda(PANDA / "panda.urdf"))
    assert robot.gripper_joints(0.03) == {
        "panda_finger_joint1": pytest.approx(0.015),
        "panda_finger_joint2": pytest.approx(0.015),
    }
    # the collision model holds the fingers at full opening: 2 x 0.04 m apart
    left = robot.frame_pose(robot.home, "panda_leftfinger").translation
    right = robot.frame_pose(robot.home, "panda_rightfinger").translation
    assert np.linalg.norm(left - right) == pytest.approx(0.08, abs=1e-9)


def test_a_mimic_joint_of_a_planning_joint_is_refused():
    with pytest.raises(RobotModelError, match="mimics planning joint 'panda_finger_joint1'"):
        RobotModel(_panda(PANDA / "panda.urdf", gripper=None))


def test_the_planning_group_can_come_from_the_srdf():
    robot = RobotModel(_panda(PANDA / "panda.urdf", group="arm"))
    assert robot.joint_names == PANDA_ARM


def test_unknown_and_disordered_planning_joints_are_refused():
    with pytest.raises(RobotModelError, match="'panda_joint9', which is not a movable joint"):
        RobotModel(_panda(PANDA / "panda.urdf", joints=["panda_joint9"]))
    with pytest.raises(RobotModelError, match="chain order"):
        RobotModel(_panda(PANDA / "panda.urdf", joints=list(reversed(PANDA_ARM))))


def test_meshes_become_convex_hulls_unless_asked_for_as_they_are():
    convex = RobotModel(_panda(PANDA / "panda.urdf"))
    mesh = RobotModel(_panda(PANDA / "panda.urdf", collision="mesh"))
    link1 = convex.geometries.index(next(g for g in convex.geometries if g.link == "panda_link1"))
    assert isinstance(convex.collision_model.geometryObjects[link1].geometry, coal.Convex)
    assert isinstance(mesh.collision_model.geometryObjects[link1].geometry, coal.BVHModelBase)


def _panda_elsewhere(tmp_path: Path) -> tuple[Path, Path]:
    """The Panda URDF in one folder, its package in another (as a ROS workspace has them)."""
    urdf = tmp_path / "description" / "panda.urdf"
    urdf.parent.mkdir(parents=True)
    shutil.copy(PANDA / "panda.urdf", urdf)
    share = tmp_path / "share"
    shutil.copytree(PANDA / "example-robot-data", share / "example-robot-data")
    return urdf, share


def test_a_mesh_that_cannot_be_found_is_an_error_at_its_urdf_line(tmp_path):
    urdf, _ = _panda_elsewhere(tmp_path)
    with pytest.raises(RobotModelError) as error:
        RobotModel(_panda(urdf))
    message = str(error.value)
    assert (
        f"{urdf}:15: link 'panda_link0': collision mesh 'package://example-robot-data/" in message
    )
    assert "not found" in message and str(urdf.parent) in message


def test_package_paths_resolve_from_package_dirs_or_the_environment(tmp_path, monkeypatch):
    urdf, share = _panda_elsewhere(tmp_path)
    assert RobotModel(_panda(urdf, package_dirs=[str(share)])).nq == 7
    monkeypatch.setenv(PACKAGE_PATH_ENV, str(share))
    assert RobotModel(_panda(urdf)).nq == 7


STL = """solid t
facet normal 0 0 1
outer loop
vertex 0 0 0
vertex 0.1 0 0
vertex 0 0.1 0
endloop
endfacet
facet normal 0 0 1
outer loop
vertex 0 0 0
vertex 0 0.1 0
vertex 0 0 0.1
endloop
endfacet
endsolid t
"""


def _two_link(joint: str = 'type="revolute"', mesh: str = "meshes/link.stl") -> str:
    return f"""<robot name="two">
  <link name="base"/>
  <link name="arm"><collision><geometry><mesh filename="{mesh}"/></geometry></collision></link>
  <link name="tip"/>
  <joint name="j1" {joint}><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="arm"/><child link="tip"/>
    <origin xyz="0.1 0 0"/></joint>
</robot>"""


def test_relative_mesh_paths_resolve_against_the_urdf(tmp_path):
    urdf = write(tmp_path, "robot/two.urdf", _two_link())
    write(tmp_path, "robot/meshes/link.stl", STL)
    robot = RobotModel(
        RobotDescription(name="two", urdf=str(urdf), tool_frame="tip", acceleration_limits=[1.0])
    )
    assert robot.meshes == [(tmp_path / "robot/meshes/link.stl").resolve()]


def test_a_continuous_joint_is_refused_with_the_fix(tmp_path):
    urdf = write(tmp_path, "two.urdf", _two_link('type="continuous"'))
    write(tmp_path, "meshes/link.stl", STL)
    description = RobotDescription(
        name="two", urdf=str(urdf), tool_frame="tip", acceleration_limits=[1.0]
    )
    with pytest.raises(RobotModelError, match=r"'j1' is 'continuous'.*type revolute"):
        RobotModel(description)


def test_a_task_names_planning_joints_and_package_dirs(tmp_path):
    urdf, _ = _panda_elsewhere(tmp_path)
    task = write(
        tmp_path,
        "task.yaml",
        f"""version: 1
name: by-path
robot:
  model:
    urdf: {urdf}
    tool_frame: panda_hand_tcp
    acceleration_limits: [10, 10, 10, 10, 10, 10, 10]
    gripper: {{max_width: 0.08, speed: 0.05, joints: [panda_finger_joint1]}}
  joints: [{", ".join(PANDA_ARM)}]
  package_dirs: [share]
  home: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
segments:
  - id: close
    plan: {{technique: tool_operation, action: close, width: 0.02}}
    behavior: robot_trajectory_restrictive
""",
    )
    problems, resolution = check_task(load_task(task))
    assert problems == []
    assert resolution is not None and resolution.robot.joint_names == PANDA_ARM


def test_a_missing_package_dir_is_located(tmp_path):
    task = write(
        tmp_path,
        "task.yaml",
        f"""version: 1
name: by-path
robot:
  model: {{urdf: {PANDA / "panda.urdf"}, tool_frame: panda_hand_tcp, acceleration_limits: [1, 1, 1, 1, 1, 1, 1]}}
  package_dirs: [nowhere]
segments:
  - id: wait
    plan: {{technique: tool_operation, action: wait}}
    behavior: human_contact
""",
    )
    problems, _ = check_task(load_task(task))
    assert [(p.line, p.code, p.message) for p in problems] == [
        (5, "file-not-found", "robot.package_dirs: no such folder 'nowhere'")
    ]


BY_PATH = f"""  model:
    urdf: {PANDA / "panda.urdf"}
    srdf: {PANDA / "panda.srdf"}
    tool_frame: panda_hand_tcp
    acceleration_limits: [859.4, 429.7, 573.0, 716.2, 859.4, 1145.9, 1145.9]  # Franka's 15, 7.5, 10, 12.5, 15, 20, 20 rad/s² in this file's degrees
    gripper: {{max_width: 0.08, speed: 0.05, joints: [panda_finger_joint1]}}
  home: [0, -45, 0, -135, 0, 90, 45]
"""


@pytest.mark.parametrize("name", ["panda", "ur5", "panda-urdf-by-path"])
def test_the_shipped_robot_task_validates_compiles_and_stops_for_a_blocking_forearm(name, tmp_path):
    from paci_cli.api import compile_task, read_plan, robot_for_plan
    from paci_cli.human.synth import Obstruction
    from tests.run.helpers import run_case, segment, segments

    task = EXAMPLES / "robots" / f"{name}.yaml"
    if name == "panda-urdf-by-path":  # the example-robot-data URDF named by path, no variables
        text = (EXAMPLES / "robots" / "panda.yaml").read_text()
        task = write(tmp_path, "by-path.yaml", text.replace("  model: panda\n", BY_PATH))
    problems, _ = check_task(load_task(task))
    assert problems == []
    out = tmp_path / "plan.json"
    compile_task(task, out)
    compile_task(task, tmp_path / "again.json")
    assert out.read_bytes() == (tmp_path / "again.json").read_bytes()  # same task, same plan
    plan = read_plan(out)
    assert plan.robot.name == (str(PANDA / "panda.urdf") if name.endswith("by-path") else name)
    tools = [s.tool for s in plan.segments if s.tool is not None]
    assert [(t.width_before, t.width_after) for t in tools] == [
        (0.085 if name == "ur5" else 0.08, 0.028),
        (0.028, 0.06),
    ]
    robot = robot_for_plan(plan, str(out))
    blocked = Obstruction("transfer-A-B", at=0.5, start=0.3, duration=3.0)
    result, _ = run_case(plan, robot, tmp_path, blocked)
    transfer = segment(result, "transfer-A-B")
    assert result.summary.status == "completed"
    assert transfer["stops"] >= 1
    assert transfer["duration"] > transfer["nominal_duration"] + 1.0
    others = [s for s in segments(result) if s["id"] != "transfer-A-B"]
    assert all(s["stops"] == 0 for s in others)


def test_every_shipped_robot_file_is_package_data():
    import tomllib

    from tests.conftest import ROOT

    patterns = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"
    ]["paci_cli"]
    package = ROOT / "paci_cli"
    covered = {p for pattern in patterns for p in package.glob(pattern)}
    shipped = {p for p in ROBOTS_DIR.rglob("*") if p.is_file() and p.suffix not in (".py", ".pyc")}
    assert shipped - covered == set()


@pytest.mark.parametrize(
    ("folder", "urdf", "package"),
    [
        ("panda", "panda.urdf", "panda_description"),
        ("ur5", "ur5.urdf", "ur_description"),
    ],
)
def test_the_installed_example_robot_data_layout_loads_with_no_search_path(
    tmp_path, folder, urdf, package
):
    """example-robot-data installs robots/PKG/urdf/X.urdf under share/example-robot-data, with
    package://example-robot-data/robots/PKG/meshes/...: the URDF's parent folders find them."""
    share = tmp_path / "cmeel.prefix" / "share"
    shutil.copytree(ROBOTS_DIR / folder / "example-robot-data", share / "example-robot-data")
    target = share / "example-robot-data" / "robots" / package / "urdf" / urdf
    target.parent.mkdir(parents=True)
    shutil.copy(ROBOTS_DIR / folder / urdf, target)
    builtin = builtin_description(folder)
    description = builtin.model_copy(
        update={"urdf": str(target), "package_dirs": [], "base_dir": str(ROBOTS_DIR / folder)}
    )
    robot = RobotModel(description)
    assert robot.joint_names == builtin.joints
    assert all(str(m).startswith(str(share)) for m in robot.meshes)


def test_a_robot_without_collision_geometry_is_refused(tmp_path):
    urdf = write(
        tmp_path,
        "two.urdf",
        _two_link().replace("<collision>", "<visual>").replace("</collision>", "</visual>"),
    )
    description = RobotDescription(
        name="two", urdf=str(urdf), tool_frame="tip", acceleration_limits=[1.0]
    )
    with pytest.raises(RobotModelError, match="no moving link has <collision> geometry"):
        RobotModel(description)


def test_the_collision_fingers_follow_the_gripper_width():
    from paci_cli.kin.collision import ObstacleShape

    robot = load_robot(builtin_description("panda"))
    q = robot.home
    tip = robot.collision_model.geometryObjects
    left = next(i for i, o in enumerate(tip) if o.name == "panda_leftfinger_3")
    right = next(i for i, o in enumerate(tip) if o.name == "panda_rightfinger_3")
    world = CollisionWorld(robot, [])

    def gap() -> float:
        g = world.geometry.geometryObjects
        return float(np.linalg.norm(g[left].placement.translation - g[right].placement.translation))

    open_gap = gap()
    world.set_gripper_width(0.02)
    assert open_gap - gap() == pytest.approx(0.06, abs=1e-9)  # each finger moved 30 mm in
    # a 1 cm cube beside the open left fingertip: in contact open, free once closed
    import pinocchio as pin

    pin.framesForwardKinematics(robot.model, robot.data, q)
    at_full = robot.finger_placements(0.08)
    tip_pose = robot.data.oMi[tip[left].parentJoint] * dict(at_full)[left]
    cube = ObstacleShape("cube", "box", (0.01, 0.01, 0.01), tuple(tip_pose.translation))
    world = CollisionWorld(robot, [cube])
    assert world.in_collision(q)
    world.set_gripper_width(0.0)
    assert not world.in_collision(q)
    assert world.with_margin(0.001).gripper_width == 0.0


@pytest.mark.parametrize("name", ["edo", "panda", "ur5"])
def test_the_drawn_outline_of_every_collision_shape_lies_on_the_shape(name):
    import pinocchio as pin

    from paci_cli.kin.collision import outline_mesh

    robot = load_robot(builtin_description(name))
    q = np.random.default_rng(3).uniform(robot.lower, robot.upper)
    data = robot.collision_model.createData()
    pin.forwardKinematics(robot.model, robot.data, q)
    pin.updateGeometryPlacements(robot.model, robot.data, robot.collision_model, data)
    probe, request = coal.Sphere(1e-6), coal.DistanceRequest()
    for index, obj in enumerate(robot.collision_model.geometryObjects):
        mesh = outline_mesh(obj.geometry)
        assert mesh is not None  # every shape is drawn
        points, triangles = mesh
        assert triangles.max() < len(points)
        pose = data.oMg[index]
        for p in points @ pose.rotation.T + pose.translation:
            result = coal.DistanceResult()
            at = coal.Transform3s(np.eye(3), p)
            distance = coal.distance(obj.geometry, pose, probe, at, request, result)
            assert distance < 1e-4  # on the surface (or inside: mesh vertices of a hull)


def test_the_joints_of_a_urdf_file_can_be_listed_without_a_description():
    from paci_cli.kin.urdf import default_planning_joints, urdf_joints

    joints = urdf_joints(PANDA / "panda.urdf")
    assert default_planning_joints(joints, ["panda_finger_joint1"]) == PANDA_ARM
    mimic = next(j for j in joints if j.name == "panda_finger_joint2")
    assert (mimic.mimic, mimic.multiplier, mimic.offset) == ("panda_finger_joint1", 1.0, 0.0)
