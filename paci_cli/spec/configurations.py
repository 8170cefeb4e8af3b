"""Resolve every start, goal and waypoint of a task to a joint configuration, checking each.

Each target is checked for the robot's joint count and limits, reachability (IK, nearest
solution to where the arm is at that point of the task) and collision with the static scene and
with the robot itself. The compiler plans between the configurations found here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from paci_cli.errors import Diagnostic
from paci_cli.kin.collision import CollisionWorld, ObstacleShape
from paci_cli.kin.ik import IkFailed, IkOptions, solve_ik
from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.spec.common import format_angle
from paci_cli.spec.geometry import BoxObstacle, CapsuleObstacle, CylinderObstacle, Scene
from paci_cli.spec.load import LoadedTask
from paci_cli.spec.targets import AnyTarget, JointTarget, LocationTarget, PoseTarget
from paci_cli.spec.task import angle_scale

Loc = tuple[str | int, ...]


@dataclass
class SegmentConfigurations:
    """Joint configurations of one segment [rad].

    Attributes:
        start: where the segment starts.
        targets: one per entry of ``plan.targets()`` (goal, or waypoints in order).
        end: where it ends (the last target, or ``start`` for a tool operation).
    """

    start: FloatArray
    targets: list[FloatArray] = field(default_factory=list)

    @property
    def end(self) -> FloatArray:
        """The configuration the segment ends in."""
        return self.targets[-1] if self.targets else self.start


def obstacle_shapes(scene: Scene) -> list[ObstacleShape]:
    """The scene's obstacles as collision shapes."""
    shapes: list[ObstacleShape] = []
    for o in scene.obstacles:
        dims: tuple[float, ...]
        if isinstance(o, BoxObstacle):
            dims = tuple(o.size)
        elif isinstance(o, CylinderObstacle | CapsuleObstacle):
            dims = (o.radius, o.length)
        else:
            dims = (o.radius,)
        x, y, z = o.pose.xyz
        shapes.append(ObstacleShape(o.name, o.kind, dims, (x, y, z), o.pose.quaternion()))
    return shapes


def target_pose(scene: Scene, target: PoseTarget | LocationTarget) -> pin.SE3:
    """The tool pose a Cartesian target asks for, in the base frame."""
    offset: list[float] = [0.0, 0.0, 0.0]
    if isinstance(target, PoseTarget):
        pose = target.pose
    else:
        pose, offset = scene.locations[target.location], list(target.offset)
    x, y, z, w = pose.quaternion()
    rotation = pin.Quaternion(w, x, y, z).normalized().matrix()
    return pin.SE3(rotation, np.array(pose.xyz, dtype=float) + np.array(offset, dtype=float))


class ConfigurationResolver:
    """Resolves targets one after another, carrying the arm's configuration along."""

    def __init__(
        self,
        loaded: LoadedTask,
        robot: RobotModel,
        world: CollisionWorld,
        ik_options: IkOptions | None = None,
    ) -> None:
        self.loaded = loaded
        self.robot = robot
        self.world = world
        self.ik_options = ik_options or IkOptions()
        self.scale = angle_scale(loaded.task.units)
        self.problems: list[Diagnostic] = []

    def _problem(self, loc: Loc, code: str, message: str, hint: str | None = None) -> None:
        self.problems.append(self.loaded.diagnostic(loc, code, message, hint))

    def check_joints(self, loc: Loc, q: FloatArray, what: str) -> bool:
        """Check a joint vector's length and limits; report problems at ``loc``."""
        robot = self.robot
        if len(q) != robot.nq:
            self._problem(
                loc,
                "dof",
                f"{what} has {len(q)} joint values; robot '{robot.name}' has {robot.nq} joints",
                "list one value per joint: " + ", ".join(robot.joint_names),
            )
            return False
        ok = True
        for j, value in enumerate(q):
            lower, upper = robot.lower[j], robot.upper[j]
            if value < lower - 1e-9 or value > upper + 1e-9:
                side, limit = ("lower", lower) if value < lower else ("upper", upper)
                self._problem(
                    (*loc, j),
                    "joint-limit",
                    f"{robot.joint_names[j]} = {format_angle(value, self.scale)} is beyond its "
                    f"{side} limit {format_angle(limit, self.scale)}",
                    f"{robot.joint_names[j]} moves within [{format_angle(lower, self.scale)}, "
                    f"{format_angle(upper, self.scale)}]",
                )
                ok = False
        return ok

    def check_free(self, loc: Loc, q: FloatArray, what: str) -> bool:
        """Check that ``q`` is free of collision; report the colliding pairs at ``loc``."""
        if not self.world.in_collision(q):
            return True
        contacts = ", ".join(str(c) for c in self.world.contacts(q))
        self._problem(
            loc,
            "collision",
            f"{what} is in collision: {contacts}",
            "move the target away from the obstacle, or change the tool orientation",
        )
        return False

    def resolve(
        self, loc: Loc, target: AnyTarget, seed: FloatArray, what: str
    ) -> FloatArray | None:
        """Configuration of a target, nearest to ``seed``; ``None`` (and a problem) if none."""
        if isinstance(target, JointTarget):
            q = np.array(target.joints, dtype=float)
            if not self.check_joints((*loc, "joints"), q, what):
                return None
            return q if self.check_free(loc, q, what) else None
        if (
            isinstance(target, LocationTarget)
            and target.location not in self.loaded.task.scene.locations
        ):
            return None  # reported by check_locations
        pose = target_pose(self.loaded.task.scene, target)
        try:
            solutions = solve_ik(self.robot, pose, seed, self.ik_options)
        except IkFailed as exc:
            x, y, z = pose.translation
            self._problem(
                loc,
                "unreachable",
                f"{what}: no joint configuration reaches the tool pose at "
                f"({x:.3f}, {y:.3f}, {z:.3f}) m within the joint limits "
                f"(best residual {exc.position_error * 1000:.1f} mm, "
                f"{np.degrees(exc.orientation_error):.1f} deg)",
                "move the target closer to the robot or change its orientation (rpy)",
            )
            return None
        for solution in solutions:
            if not self.world.in_collision(solution.q):
                return solution.q
        self.check_free(loc, solutions[0].q, what)
        return None

    def resolve_task(self) -> tuple[FloatArray, list[SegmentConfigurations | None]]:
        """Resolve the home configuration and every segment in order."""
        task = self.loaded.task
        home = (
            np.array(task.robot.home, dtype=float)
            if task.robot.home is not None
            else self.robot.home
        )
        home_loc: Loc = ("robot", "home") if task.robot.home is not None else ("robot",)
        home_ok = self.check_joints(home_loc, home, "robot.home")
        if home_ok:
            self.check_free(home_loc, home, "robot.home")
        current = home if home_ok else self.robot.home
        out: list[SegmentConfigurations | None] = []
        for i, segment in enumerate(task.segments):
            plan_loc: Loc = ("segments", i, "plan")
            name = f"segment '{segment.id}'"
            start_target = segment.plan.start_target()
            ok = True
            if start_target is not None:
                q = self.resolve((*plan_loc, "start"), start_target, current, f"{name} start")
                if q is None:
                    ok = False
                else:
                    current = q
            configs = SegmentConfigurations(start=current)
            for ref in segment.plan.targets():
                label = ".".join(str(p) for p in ref.path)
                q = self.resolve((*plan_loc, *ref.path), ref.target, current, f"{name} {label}")
                if q is None:
                    ok = False
                    continue
                configs.targets.append(q)
                current = q
            out.append(configs if ok else None)
        return home, out


def resolve_configurations(
    loaded: LoadedTask, robot: RobotModel, ik_options: IkOptions | None = None
) -> tuple[FloatArray, list[SegmentConfigurations | None], list[Diagnostic]]:
    """Resolve and check every configuration of a task (see :class:`ConfigurationResolver`)."""
    world = CollisionWorld(robot, obstacle_shapes(loaded.task.scene))
    resolver = ConfigurationResolver(loaded, robot, world, ik_options)
    home, segments = resolver.resolve_task()
    return home, segments, resolver.problems
