"""The robot backend interface the online loop drives."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

from paci_cli.kin.robot import FloatArray


@runtime_checkable
class RobotBackend(Protocol):
    """A robot the loop commands once per control cycle.

    ``realtime`` backends are paced by the wall clock; the others run as fast as the CPU allows
    on the simulated clock.
    """

    realtime: bool

    def start(self, q: FloatArray) -> None:
        """Prepare to move from configuration ``q`` [rad]."""
        ...

    def read_state(self) -> FloatArray:
        """The measured joint configuration [rad]."""
        ...

    def write_command(self, q: FloatArray, qd: FloatArray) -> None:
        """Command the joint position [rad] (and velocity [rad/s]) for this cycle."""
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
