"""Resolve every start, goal and waypoint of a task to a joint configuration, checking each.

Each target is checked for the robot's joint count and limits, reachability (IK, nearest
solution to where the arm is at that point of the task) and collision with the static scene and
with the robot itself. The compiler plans between the configurations found here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
import pinocchio as pin

from paci_cli.errors import Diagnostic
from paci_cli.formats.common import format_angle
from paci_cli.formats.geometry import BoxObstacle, Branch, CapsuleObstacle, CylinderObstacle, Scene
from paci_cli.formats.targets import AnyTarget, JointTarget, LocationTarget, PoseTarget
from paci_cli.kin.collision import CollisionWorld, Contact, ObstacleShape
from paci_cli.kin.ik import IkFailed, IkOptions, solve_ik
from paci_cli.kin.planning import PLANNING_MARGIN
from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.spec.load import LoadedTask
from paci_cli.spec.task import angle_scale

Loc = tuple[str | int, ...]

BRANCH_SWITCH_SWING = 1.0
"""[rad]: a change of IK branch whose largest joint motion exceeds this is warned about."""

RECONFIGURATION_MOVE = 0.10
"""[m]: numerical-IK robots: a joint swing over BRANCH_SWITCH_SWING for a tool move shorter than
this is warned about (the arm reconfigures rather than moves)."""


def _joints_text(q: FloatArray, scale: float) -> str:
    unit = "deg" if abs(scale - math.pi / 180.0) < 1e-12 else "rad"
    values = [float(v) / scale for v in q]
    return "[" + ", ".join(f"{round(v, 1) or 0.0:.1f}" for v in values) + f"] {unit}"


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
        self.margin_world = world.with_margin(PLANNING_MARGIN)
        self._branch_loc: Loc = ()  # where the branch of the target being resolved is written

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
        found = self.world.contacts(q)
        contacts = ", ".join(str(c) for c in found)
        self._problem(
            self._obstacle_or(loc, found),
            "collision",
            f"{what} is in collision: {contacts}",
            "move the target away from the obstacle, or change the tool orientation",
        )
        return False

    def _obstacle_or(self, loc: Loc, contacts: list[Contact]) -> Loc:
        """``loc``, or an obstacle in contact that a more derived file wrote (see below)."""
        names = {c.second for c in contacts} | {c.first for c in contacts}
        obstacles = [
            ("scene", "obstacles", k, "pose")
            for k, o in enumerate(self.loaded.task.scene.obstacles)
            if o.name in names
        ]
        return self._most_derived(loc, *obstacles)

    def _most_derived(self, *locs: Loc) -> Loc:
        """Of places in the file chain, the one written in the most derived file (child first).

        A derived task that changes a location gets its kinematic problems at its own line,
        not at the parent's segment that names the location.
        """
        order = {display: k for k, (display, _) in enumerate(self.loaded.chain)}
        return min(locs, key=lambda loc: order.get(self.loaded.mark(*loc).file, len(order)))

    def _pins(
        self, target: PoseTarget | LocationTarget
    ) -> tuple[list[float] | None, Branch | None, Loc]:
        """The ``near`` and ``branch`` a Cartesian target asks for, and where ``near`` is."""
        near, branch = target.near, target.branch
        near_loc: Loc = ("near",)
        if isinstance(target, LocationTarget):
            location = self.loaded.task.scene.locations[target.location]
            if near is None and location.near is not None:
                near, near_loc = location.near, ("@location", target.location, "near")
            if branch is None and location.branch is not None:
                branch = location.branch
                self._branch_loc = ("scene", "locations", target.location, "branch")
        return near, branch, near_loc

    def resolve(
        self, loc: Loc, target: AnyTarget, seed: FloatArray, what: str
    ) -> FloatArray | None:
        """Configuration of a target, nearest to ``seed``; ``None`` (and a problem) if none."""
        if isinstance(target, JointTarget):
            q = np.array(target.joints, dtype=float)
            if not self.check_joints((*loc, "joints"), q, what):
                return None
            if not self.check_free(loc, q, what):
                return None
            self.check_margin(loc, q, what)
            return q
        if (
            isinstance(target, LocationTarget)
            and target.location not in self.loaded.task.scene.locations
        ):
            return None  # reported by check_locations
        if isinstance(target, LocationTarget):
            loc = self._most_derived(loc, ("scene", "locations", target.location))
        self._branch_loc = (*loc, "branch")
        near, branch, near_loc = self._pins(target)
        if near is not None:
            where = (
                ("scene", "locations", *near_loc[1:])
                if near_loc[0] == "@location"
                else (*loc, *near_loc)
            )
            q_near = np.array(near, dtype=float)
            if not self.check_joints(where, q_near, f"{what} near"):
                return None
            seed = q_near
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
        candidates = [s.q for s in solutions]
        if branch is not None:
            candidates = self._on_branch(loc, candidates, branch, what)
            if not candidates:
                return None
        for q in candidates:
            if not self.world.in_collision(q):
                self.check_margin(loc, q, what)
                if near is None and branch is None:
                    self.check_branch_switch(loc, seed, q, what)
                return q
        self.check_free(loc, candidates[0], what)
        return None

    def _on_branch(
        self, loc: Loc, candidates: list[FloatArray], branch: Branch, what: str
    ) -> list[FloatArray]:
        """The candidates on ``branch``; a problem when the robot has no named branches."""
        if self.robot.description.analytic_ik != "edo":
            self._problem(
                self._branch_loc,
                "ik-branch",
                f"{what}: robot '{self.robot.name}' has no named IK branches",
                "pin the solution with `near: [...]` (a joint configuration close to it)",
            )
            return []
        from paci_cli.kin.ik_edo import branch_of, branch_text

        wanted = {k: v for k, v in branch.model_dump().items() if v is not None}
        kept = [q for q in candidates if wanted.items() <= branch_of(q).items()]
        if not kept:
            found = ", ".join(branch_text(branch_of(q)) for q in candidates)
            self._problem(
                self._branch_loc,
                "ik-branch",
                f"{what}: no solution within the joint limits is on branch "
                f"{', '.join(f'{k} {v}' for k, v in wanted.items())} (solutions: {found})",
                "drop or change a flag, or move the target",
            )
        return kept

    def check_margin(self, loc: Loc, q: FloatArray, what: str) -> None:
        """Warn when a robot link is within the planner's clearance margin of an obstacle."""
        if not self.margin_world.in_collision(q):
            return
        found = self.margin_world.contacts(q)
        contacts = ", ".join(str(c) for c in found)
        self.problems.append(
            replace(
                self.loaded.diagnostic(
                    self._obstacle_or(loc, found),
                    "planning-margin",
                    f"{what}: within {PLANNING_MARGIN * 100:g} cm (the clearance planned motions "
                    f"keep) of an obstacle: {contacts}",
                    "compile may find no path to or from it: move it at least "
                    f"{PLANNING_MARGIN * 100:g} cm away (e.g. raise it)",
                ),
                severity="warning",
            )
        )

    def check_branch_switch(self, loc: Loc, previous: FloatArray, q: FloatArray, what: str) -> None:
        """Warn when the chosen solution is likely another IK branch than ``previous``'s.

        The e.DO names its branches: a change of branch with a joint swing over
        :data:`BRANCH_SWITCH_SWING` is warned about. Robots with numerical IK have no names; a
        swing over that much for a tool move shorter than :data:`RECONFIGURATION_MOVE` is.
        """
        if len(previous) != len(q):
            return
        swing = float(np.max(np.abs(q - previous)))
        if swing < BRANCH_SWITCH_SWING:
            return
        hint = "pin a seed (`near: [...]`) on the target or location, or change its rpy"
        if self.robot.description.analytic_ik == "edo":
            from paci_cli.kin.ik_edo import branch_of, branch_text

            before, after = branch_of(previous), branch_of(q)
            if before == after:
                return
            message = (
                f"{what}: the nearest IK solution is on branch {branch_text(after)}, the arm "
                f"comes from {branch_text(before)}: joints swing up to "
                f"{format_angle(swing, self.scale)}: {_joints_text(q, self.scale)}"
            )
            hint = "pin a branch (`branch: {shoulder: front, elbow: up, wrist: noflip}`) or a " + (
                hint.removeprefix("pin ")
            )
        else:
            moved = float(
                np.linalg.norm(
                    self.robot.tool_pose(q).translation - self.robot.tool_pose(previous).translation
                )
            )
            if moved >= RECONFIGURATION_MOVE:
                return
            message = (
                f"{what}: the IK solution swings a joint {format_angle(swing, self.scale)} for a "
                f"tool move of {moved:.3f} m, probably onto another IK branch: "
                f"{_joints_text(q, self.scale)}"
            )
        self.problems.append(
            replace(self.loaded.diagnostic(loc, "ik-branch", message, hint), severity="warning")
        )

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
        gripper = self.robot.gripper
        for i, segment in enumerate(task.segments):
            width = getattr(segment.plan, "width", None)
            # out of range: check_gripper reports it
            if (
                gripper is not None
                and width is not None
                and gripper.min_width <= width <= (gripper.max_width)
            ):
                self.world.set_gripper_width(width)
                self.margin_world.set_gripper_width(width)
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
        if gripper is not None:  # unused locations are checked with the gripper open
            self.world.set_gripper_width(gripper.max_width)
            self.margin_world.set_gripper_width(gripper.max_width)
        self.check_unused_locations(home)
        return home, out

    def check_unused_locations(self, home: FloatArray) -> None:
        """Locations no segment names are checked too (reach, collision, margin) from home."""
        task = self.loaded.task
        used: set[str] = set()
        for segment in task.segments:
            refs = [segment.plan.start_target(), *(r.target for r in segment.plan.targets())]
            used |= {r.location for r in refs if isinstance(r, LocationTarget)}
        for name in task.scene.locations:
            if name not in used:
                self.resolve(
                    ("scene", "locations", name),
                    LocationTarget(location=name),
                    home,
                    f"location '{name}' (used by no segment)",
                )


def resolve_configurations(
    loaded: LoadedTask, robot: RobotModel, ik_options: IkOptions | None = None
) -> tuple[FloatArray, list[SegmentConfigurations | None], list[Diagnostic]]:
    """Resolve and check every configuration of a task (see :class:`ConfigurationResolver`)."""
    world = CollisionWorld(robot, obstacle_shapes(loaded.task.scene))
    resolver = ConfigurationResolver(loaded, robot, world, ik_options)
    home, segments = resolver.resolve_task()
    return home, segments, resolver.problems
