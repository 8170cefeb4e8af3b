"""The direct-library baseline: the same motions as a compile, with pinocchio, coal, OMPL, toppra.

A minimal pipeline a robotics engineer would write by hand for the motions of a compiled plan
(read from the plan, so both do the same work):

- a free motion (``user_defined``): its straight joint line checked with
  ``pin.computeCollisions`` every 0.02 rad; where it is blocked, OMPL RRTConnect (range 0.5 rad,
  the same checks) and ``PathSimplifier.reduceVertices``; the path densified to 0.05 rad;
- a tool line (``relevant_trajectory``): the tool pose interpolated every 5 mm / 2° (linear
  translation, SLERP), each sample solved by damped least-squares IK on pinocchio from the
  previous sample, and collision-checked;
- every motion retimed by toppra (seidel, ``ParametrizeConstAccel``, 100 gridpoints per rad,
  40..400) within the segment's scaled limits and sampled vectorised every 0.01 s.

Not included (paci does them and the baseline does not): reading and validating the task file,
the safety margin and endpoint relief of paci's planning checks, finger placement and payload,
shortcutting, the check of the retimed trajectory's limits, the plan model and its hash.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

DENSIFY = 0.05  # [rad]
RESOLUTION = 0.02  # [rad]
POSITION_STEP = 0.005  # [m]
ROTATION_STEP = 0.035  # [rad]


@dataclass(frozen=True)
class Motion:
    """One motion of a plan: its kind, end configurations [rad] and limit scales."""

    id: str
    line: bool
    start: np.ndarray
    goal: np.ndarray
    velocity_scale: float
    acceleration_scale: float


def motions_of(plan: Any) -> list[Motion]:
    """The motions of a compiled plan (tool operations and waits have none)."""
    out = []
    for s in plan.segments:
        if s.kind != "motion":
            continue
        q = np.asarray(s.trajectory.q, dtype=float)
        out.append(
            Motion(
                s.id,
                s.technique == "relevant_trajectory",
                q[0],
                q[-1],
                s.velocity_scale,
                s.acceleration_scale,
            )
        )
    return out


class Baseline:
    """The direct pipeline over the motions of one plan; :meth:`run` is the timed work."""

    def __init__(self, task: Path, plan: Any) -> None:
        from paci_cli.api import robot_for_plan
        from paci_cli.spec.configurations import obstacle_shapes
        from paci_cli.spec.load import load_task

        self.robot = robot_for_plan(plan, "plan")
        self.shapes = obstacle_shapes(load_task(task).task.scene)
        self.motions = motions_of(plan)
        self.planned: list[str] = []  # motions that needed OMPL in the last run

    def _world(self) -> tuple[Any, Any, Any, Any]:
        import pinocchio as pin

        robot = self.robot
        gm = pin.GeometryModel()
        for obj in robot.collision_model.geometryObjects:
            gm.addGeometryObject(
                pin.GeometryObject(obj.name, obj.parentJoint, obj.placement, obj.geometry)
            )
        first = len(robot.geometries)
        for shape in self.shapes:
            gm.addGeometryObject(
                pin.GeometryObject(shape.name, 0, shape.placement(), shape.geometry())
            )
        for i, j in robot.self_pairs:
            gm.addCollisionPair(pin.CollisionPair(i, j))
        for i, info in enumerate(robot.geometries):
            if info.joint != 0:
                for k in range(first, first + len(self.shapes)):
                    gm.addCollisionPair(pin.CollisionPair(i, k))
        model = robot.model
        return model, model.createData(), gm, gm.createData()

    def run(self) -> int:
        """Plan and retime every motion; return the trajectory samples produced."""
        import pinocchio as pin

        model, data, gm, gd = self._world()

        def free(q: np.ndarray) -> bool:
            return not pin.computeCollisions(model, data, gm, gd, q, True)

        samples = 0
        self.planned = []
        for motion in self.motions:
            if motion.line:
                path = self._tool_line(motion, model, free)
            else:
                path = self._free_motion(motion, free)
            samples += self._retime(path, motion)
        return samples

    def _free_motion(self, motion: Motion, free: Any) -> np.ndarray:
        a, b = motion.start, motion.goal
        n = max(2, math.ceil(float(np.linalg.norm(b - a)) / RESOLUTION) + 1)
        line = a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)
        if all(free(q) for q in line):
            return _densify(np.array([a, b]))
        self.planned.append(motion.id)
        return _densify(_rrt_connect(a, b, self.robot.lower, self.robot.upper, free))

    def _tool_line(self, motion: Motion, model: Any, free: Any) -> np.ndarray:
        import pinocchio as pin

        data = model.createData()
        frame = model.getFrameId(self.robot.tool_frame)
        pin.framesForwardKinematics(model, data, motion.start)
        first = pin.SE3(data.oMf[frame])
        pin.framesForwardKinematics(model, data, motion.goal)
        last = pin.SE3(data.oMf[frame])
        delta = pin.log6(first.actInv(last))
        distance = float(np.linalg.norm(last.translation - first.translation))
        angle = float(np.linalg.norm(delta.angular))
        n = max(1, math.ceil(max(distance / POSITION_STEP, angle / ROTATION_STEP)))
        q = motion.start.copy()
        path = [q.copy()]
        for k in range(1, n + 1):
            u = k / n
            rotation = first.rotation @ pin.exp3(u * pin.log3(first.rotation.T @ last.rotation))
            translation = first.translation + u * (last.translation - first.translation)
            q = _ik(model, data, frame, pin.SE3(rotation, translation), q)
            if not free(q):
                raise RuntimeError(f"{motion.id}: a tool-line sample collides")
            path.append(q.copy())
        return np.array(path)

    def _retime(self, path: np.ndarray, motion: Motion) -> int:
        import toppra
        import toppra.algorithm as algo
        import toppra.constraint as constraint

        steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
        path = path[np.concatenate([[True], steps > 1e-9])]
        if len(path) < 2:
            return 1
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
        spline = toppra.SplineInterpolator(s, path)
        v = self.robot.velocity_limits * motion.velocity_scale
        a = self.robot.acceleration_limits * motion.acceleration_scale
        count = int(np.clip(s[-1] * 100.0, 40, 400))
        grid = np.linspace(0.0, s[-1], count)
        grid[-1] = spline.path_interval[1]
        instance = algo.TOPPRA(
            [
                constraint.JointVelocityConstraint(np.stack([-v, v], axis=1)),
                constraint.JointAccelerationConstraint(np.stack([-a, a], axis=1)),
            ],
            spline,
            gridpoints=grid,
            solver_wrapper="seidel",
            parametrizer="ParametrizeConstAccel",
        )
        trajectory = instance.compute_trajectory(0.0, 0.0)
        if trajectory is None:
            raise RuntimeError(f"{motion.id}: toppra found no parameterisation")
        t = np.arange(0.0, trajectory.duration, 0.01)
        trajectory(t), trajectory(t, 1), trajectory(t, 2)
        return len(t)


def _ik(model: Any, data: Any, frame: int, target: Any, q: np.ndarray) -> np.ndarray:
    """Damped least-squares IK from ``q`` (the previous sample) to ``target``."""
    import pinocchio as pin

    q = q.copy()
    for _ in range(50):
        pin.framesForwardKinematics(model, data, q)
        error = pin.log6(data.oMf[frame].actInv(target)).vector
        if float(np.linalg.norm(error)) < 1e-8:
            return q
        jacobian = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL)
        step = jacobian.T @ np.linalg.solve(jacobian @ jacobian.T + 1e-10 * np.eye(6), error)
        q = pin.integrate(model, q, step)
    raise RuntimeError("IK did not converge")


def _densify(path: np.ndarray) -> np.ndarray:
    out = [path[0]]
    for a, b in itertools.pairwise(path):
        n = max(1, math.ceil(float(np.linalg.norm(b - a)) / DENSIFY))
        out.extend(a + (b - a) * (k / n) for k in range(1, n + 1))
    return np.array(out)


def _rrt_connect(
    start: np.ndarray, goal: np.ndarray, lower: np.ndarray, upper: np.ndarray, free: Any
) -> np.ndarray:
    """OMPL RRTConnect between two configurations, vertices reduced."""
    import ompl.base as ob
    import ompl.geometric as og
    import ompl.util as ou

    dof = len(start)
    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(1)
    ou.setLogLevel(ou.LOG_WARN)
    space = ob.RealVectorStateSpace(dof)
    bounds = ob.RealVectorBounds(dof)
    for i in range(dof):
        bounds.setLow(i, float(lower[i]))
        bounds.setHigh(i, float(upper[i]))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)
    buffer = np.empty(dof)

    def valid(state: Any) -> bool:
        for i in range(dof):
            buffer[i] = state[i]
        return bool(free(buffer))

    setup.setStateValidityChecker(valid)
    info = setup.getSpaceInformation()
    info.setStateValidityCheckingResolution(RESOLUTION / space.getMaximumExtent())
    planner = og.RRTConnect(info)
    planner.setRange(0.5)
    setup.setPlanner(planner)
    a, b = space.allocState(), space.allocState()
    a[0:dof] = [float(x) for x in start]
    b[0:dof] = [float(x) for x in goal]
    setup.setStartAndGoalStates(a, b)
    setup.setup()
    if not setup.solve(ob.timedPlannerTerminationCondition(0.9)) or (
        not setup.haveExactSolutionPath()
    ):
        raise RuntimeError("RRTConnect found no path")
    path = setup.getSolutionPath()
    og.PathSimplifier(info).reduceVertices(path)
    states = path.getStates()
    return np.array([[s[i] for i in range(dof)] for s in states])
