"""Switch off the collision pairs of a world that no configuration can bring into contact.

Every point of a robot shape lies, for any joint angles, within the sum of the link lengths
from its chain's first joint (plus the shape's extent) of that joint's origin, which does not
move. An obstacle farther than its margin (plus 0.1 mm, far beyond coal's tolerance) from that
ball can never touch the shape: the pair is switched off, and every collision check of the
world gives the answer it gives with all pairs, for less work.
"""

from __future__ import annotations

import weakref

import coal
import numpy as np

from paci_cli.kin.collision import CollisionWorld
from paci_cli.kin.robot import RobotModel

SLACK = 1e-4
"""A pair is switched off only when the obstacle is this much farther than its margin [m]."""
REVOLUTE = {"JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned"}
"""Joint models whose links keep their lengths (one angle each)."""

_REACH: weakref.WeakKeyDictionary[RobotModel, dict[int, tuple[int, float]]] = (
    weakref.WeakKeyDictionary()
)
"""Per robot: per shape that can be switched off, (anchor joint, reach [m])."""


def _reach(robot: RobotModel) -> dict[int, tuple[int, float]]:
    """Per moving shape but the fingers: its chain's first joint and how far it reaches from it.

    Empty for a robot with other joints than single revolute ones.
    """
    known = _REACH.get(robot)
    if known is not None:
        return known
    model, geometry = robot.model, robot.collision_model
    reach: dict[int, tuple[int, float]] = {}
    if all(
        model.joints[j].shortname() in REVOLUTE and model.joints[j].nq == 1
        for j in range(1, model.njoints)
    ):
        links = [float(np.linalg.norm(p.translation)) for p in model.jointPlacements]
        fingers = {index for index, _ in robot.finger_placements(0.0)}
        for index, obj in enumerate(geometry.geometryObjects):
            if obj.parentJoint == 0 or index in fingers:
                continue
            chain = list(model.supports[obj.parentJoint])[1:]  # the base's joint first
            shape = obj.geometry
            shape.computeLocalAABB()
            reach[index] = (
                chain[0],
                sum(links[m] for m in chain[1:])
                + float(np.linalg.norm(obj.placement.translation))
                + float(np.linalg.norm(shape.aabb_center))
                + float(shape.aabb_radius),
            )
    _REACH[robot] = reach
    return reach


def switch_off_unreachable(world: CollisionWorld) -> int:
    """Switch off the robot-obstacle pairs of ``world`` that can never collide; how many.

    Robots with other joints than single revolute ones are left as they are, and so are the
    shapes the gripper moves (their placement changes with the opening).
    """
    reach = _reach(world.robot)
    if not reach:
        return 0
    model, geometry, data = world.model, world.geometry, world.geometry_data
    objects, requests = geometry.geometryObjects, data.collisionRequests
    request, result = coal.DistanceRequest(), coal.DistanceResult()
    point = coal.Sphere(0.0)
    gaps: dict[tuple[int, int], float] = {}  # (obstacle, anchor joint) -> distance [m]
    off = 0
    offset = world.robot_offset  # the world's robot shapes follow its obstacles
    for k, pair in enumerate(geometry.collisionPairs):
        mover, fixed = pair.first, pair.second
        if mover < offset:
            mover, fixed = fixed, mover
        if fixed >= offset or mover - offset not in reach:
            continue  # two robot shapes, a finger, or a shape on the base
        anchor, radius = reach[mover - offset]
        gap = gaps.get((fixed, anchor))
        if gap is None:
            obstacle, origin = objects[fixed], model.jointPlacements[anchor]
            result.clear()
            gap = gaps[(fixed, anchor)] = coal.distance(
                obstacle.geometry,
                coal.Transform3s(obstacle.placement.rotation, obstacle.placement.translation),
                point,
                coal.Transform3s(np.eye(3), origin.translation),
                request,
                result,
            )
        if gap - radius > requests[k].security_margin + SLACK:
            world.switch_off_pair(k)
            off += 1
    return off
