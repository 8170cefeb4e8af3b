"""The robot backend contract: what the online loop needs from a robot.

A backend module defines a class with ``OPTIONS`` (option name → one-line help, shown by
``paci kinds``) and ``from_options(options, context)``, and registers it in
:data:`paci_cli.backends.BACKENDS` (built-ins) or through the ``paci.backends`` entry-point
group (third-party packages). The loop drives an instance: :meth:`RobotBackend.connect` once
before anything is written, :meth:`~RobotBackend.start`, then once per control cycle
:meth:`~RobotBackend.read_state`, :meth:`~RobotBackend.fault` and
:meth:`~RobotBackend.write_command`, and :meth:`~RobotBackend.close` at the end.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar, NamedTuple, Protocol, runtime_checkable

from paci_cli.kin.robot import FloatArray


class JointFeedback(NamedTuple):
    """A measured joint state.

    Attributes:
        q: joint positions [rad].
        stamp: when it was measured or received, on the backend's clock [s] (monotonic for a
            real robot, the simulated time for a simulation).
        age: how old it was when read [s].
    """

    q: FloatArray
    stamp: float
    age: float


@dataclass(frozen=True)
class BackendContext:
    """What a backend is told about the run when it is created.

    Attributes:
        joint_names: the plan's joints, in order.
        lower, upper: joint position limits [rad].
        velocity_limits: [rad/s]; every command must stay within them.
        acceleration_limits: [rad/s²].
        run_dir: the run directory being written, or ``None``; a backend may add its own
            files there when it closes (the e.DO backend writes ``robot.csv``).
    """

    joint_names: tuple[str, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    velocity_limits: tuple[float, ...]
    acceleration_limits: tuple[float, ...]
    run_dir: Path | None = None


@runtime_checkable
class RobotBackend(Protocol):
    """A robot the loop commands once per control cycle.

    ``realtime`` backends are paced by the wall clock (the loop sleeps out each cycle); the
    others run as fast as the CPU allows on the simulated clock.
    """

    realtime: bool

    def connect(self, q: FloatArray) -> None:
        """Open the link and check the robot can start at ``q`` [rad] (raise ``BackendError``)."""
        ...

    def start(self, q: FloatArray) -> None:
        """Prepare to move from configuration ``q`` [rad]."""
        ...

    def read_state(self) -> FloatArray:
        """The measured joint configuration [rad]."""
        ...

    def read_feedback(self) -> JointFeedback:
        """The measured joint configuration with its time stamp."""
        ...

    def fault(self) -> str | None:
        """Why the robot cannot go on (link lost, no feedback, braked, error), or ``None``.

        The loop checks it every cycle; a reason hands control to the fail-safe. A backend
        that faults stops sending motion on its own.
        """
        ...

    def write_command(self, q: FloatArray, qd: FloatArray) -> None:
        """Command the joint position [rad] (and velocity [rad/s]) for this cycle."""
        ...

    def ready(self) -> bool:
        """True when the robot has done what it was commanded (arm and gripper at rest).

        A segment ends only when its trajectory is done and the backend is ready (paper §4:
        the next segment starts when the previous one has reported completion).
        """
        ...

    def stop(self) -> None:
        """Stop now (the loop has already decelerated within limits)."""
        ...

    def gripper(self, width: float) -> None:
        """Move the gripper to ``width`` [m]."""
        ...

    def alert(self, on: bool, message: str) -> None:
        """Switch the operator alert on or off."""
        ...

    def close(self) -> None:
        """Release the robot."""
        ...


class BackendKind(Protocol):
    """What a backend module registers: its options and a factory."""

    OPTIONS: ClassVar[dict[str, str]]

    @classmethod
    def from_options(cls, options: Mapping[str, str], context: BackendContext) -> RobotBackend:
        """Create the backend from ``--backend-option`` values (raise ``ValueError``)."""
        ...
