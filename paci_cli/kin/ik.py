"""Inverse kinematics: damped least squares within the joint limits, from several seeds.

Each seed runs a Levenberg-Marquardt iteration on the SE(3) log error of the tool frame (the
damping grows with the error, which keeps far-off seeds stable and lets near ones converge
quadratically), clipping the configuration to the joint limits after every step.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from paci_cli.kin.robot import FloatArray, RobotModel

MAX_TARGET_DISTANCE = 100.0
"""Targets farther than this from the base [m] are refused at once (no arm reaches them)."""


@dataclass(frozen=True, slots=True)
class IkOptions:
    """Tunables of :func:`solve_ik`.

    Attributes:
        max_iterations: per seed.
        position_tolerance: accepted position error [m].
        orientation_tolerance: accepted orientation error [rad].
        damping: constant part of the Levenberg-Marquardt damping [-]; the damping used is
            ``damping + error_damping * |e|^2`` (e: the 6-D pose error).
        error_damping: factor of the error-dependent damping [-].
        random_seeds: random starting configurations tried besides the reference one.
        fallback_seeds: further random starts tried only when none of the above converged
            (targets near the joint limits have few solutions).
        seed: seed of the random starting configurations.
    """

    max_iterations: int = 100
    position_tolerance: float = 1e-4
    orientation_tolerance: float = 1e-3
    damping: float = 1e-6
    error_damping: float = 1e-3
    random_seeds: int = 6
    fallback_seeds: int = 34
    seed: int = 0

    def __post_init__(self) -> None:
        if self.max_iterations < 1 or self.random_seeds < 0 or self.fallback_seeds < 0:
            raise ValueError("max_iterations must be >= 1 and random_seeds >= 0")
        if self.position_tolerance <= 0 or self.orientation_tolerance <= 0:
            raise ValueError("tolerances must be > 0")


class IkSolution(NamedTuple):
    """A configuration reaching the target, and how far it is from the reference one."""

    q: FloatArray
    position_error: float
    orientation_error: float
    distance: float


class IkFailed(Exception):
    """No seed converged within the joint limits; the best residual is kept.

    Attributes:
        position_error: best position error reached [m].
        orientation_error: orientation error at that configuration [rad].
    """

    def __init__(self, position_error: float, orientation_error: float) -> None:
        super().__init__(
            f"no IK solution: best residual {position_error * 1000:.1f} mm, "
            f"{np.degrees(orientation_error):.1f} deg"
        )
        self.position_error = position_error
        self.orientation_error = orientation_error


def _descend(
    robot: RobotModel, data: Any, target: Any, q0: FloatArray, options: IkOptions
) -> tuple[FloatArray, float, float]:
    model = robot.model
    q = q0.copy()
    frame = robot.tool_frame_id
    eye = np.eye(6)
    err_p = err_r = float("inf")
    for _ in range(options.max_iterations):
        pin.framesForwardKinematics(model, data, q)
        current_to_target = data.oMf[frame].actInv(target)
        err = pin.log6(current_to_target).vector
        err_p = float(np.linalg.norm(data.oMf[frame].rotation @ err[:3]))
        err_r = float(np.linalg.norm(err[3:]))
        if err_p < options.position_tolerance and err_r < options.orientation_tolerance:
            break
        jac = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL)
        jac = pin.Jlog6(current_to_target) @ jac
        damping = options.damping + options.error_damping * float(err @ err)
        step = jac.T @ np.linalg.solve(jac @ jac.T + damping * eye, err)
        q = np.clip(pin.integrate(model, q, step), robot.lower, robot.upper)
    return q, err_p, err_r


def analytic_solver(robot: RobotModel) -> Any:
    """The robot's closed-form IK solver (built once per robot), or ``None`` if it has none."""
    solver = getattr(robot, "_analytic_ik", None)
    if solver is None and robot.description.analytic_ik == "edo":
        from paci_cli.kin.ik_edo import EdoIk

        solver = EdoIk(robot)
        robot._analytic_ik = solver  # type: ignore[attr-defined]
    return solver


def solve_ik(
    robot: RobotModel, target: Any, q_ref: FloatArray, options: IkOptions | None = None
) -> list[IkSolution]:
    """Find configurations whose tool frame reaches ``target``.

    Robots with a closed-form solver (the e.DO) get every exact solution; others run the
    numerical solver from ``q_ref`` and seeded random starts.

    Args:
        robot: the robot.
        target: desired tool pose in the base frame (``pin.SE3``).
        q_ref: reference configuration [rad]; the first seed and the measure of nearness.
        options: tunables; defaults when ``None``.

    Returns:
        Distinct solutions within the joint limits, nearest to ``q_ref`` first (never empty).

    Raises:
        IkFailed: no seed converged.
        ValueError: ``q_ref`` is not one finite value per joint (the caller checks the dof).
    """
    options = options or IkOptions()
    q_ref = np.asarray(q_ref, dtype=float)
    if q_ref.shape != (robot.nq,) or not np.all(np.isfinite(q_ref)):
        raise ValueError(
            f"q_ref must be {robot.nq} finite joint values [rad], got shape {q_ref.shape}"
        )
    with np.errstate(over="ignore", invalid="ignore"):
        far = float(np.linalg.norm(np.asarray(target.translation, dtype=float)))
    if not far <= MAX_TARGET_DISTANCE:  # beyond any arm (or not finite): no solution
        raise IkFailed(far, 0.0)
    analytic = analytic_solver(robot)
    if analytic is not None:
        exact = analytic.solve(target)
        if exact:
            return sorted(
                (IkSolution(q, 0.0, 0.0, float(np.linalg.norm(q - q_ref))) for q in exact),
                key=lambda s: s.distance,
            )
    rng = np.random.default_rng(options.seed)
    data = robot.model.createData()
    seeds = [np.clip(q_ref, robot.lower, robot.upper)]
    seeds += [rng.uniform(robot.lower, robot.upper) for _ in range(options.random_seeds)]
    fallback = [rng.uniform(robot.lower, robot.upper) for _ in range(options.fallback_seeds)]
    solutions: list[IkSolution] = []
    best = (float("inf"), float("inf"))
    for index, seed in enumerate(seeds + fallback):
        if index >= len(seeds) and solutions:
            break
        q, err_p, err_r = _descend(robot, data, target, seed, options)
        if err_p < options.position_tolerance and err_r < options.orientation_tolerance:
            distance = float(np.linalg.norm(q - q_ref))
            if all(np.linalg.norm(q - s.q) > 1e-3 for s in solutions):
                solutions.append(IkSolution(q, err_p, err_r, distance))
        elif err_p < best[0]:
            best = (err_p, err_r)
    if not solutions:
        raise IkFailed(*best)
    return sorted(solutions, key=lambda s: s.distance)
