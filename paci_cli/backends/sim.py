"""The simulated backend: a kinematic robot that is exactly where it was commanded."""

from __future__ import annotations

import numpy as np

from paci_cli.kin.robot import FloatArray


class SimBackend:
    """Kinematic simulation: the commanded position is the measured one; simulated clock."""

    realtime = False

    def __init__(self) -> None:
        self.q: FloatArray = np.zeros(0)
        self.width: float | None = None
        self.alerting = False
        self.commands = 0

    def start(self, q: FloatArray) -> None:
        """Place the robot at ``q`` [rad]."""
        self.q = np.array(q, dtype=float)

    def read_state(self) -> FloatArray:
        """The configuration last commanded [rad]."""
        return self.q

    def write_command(self, q: FloatArray, qd: FloatArray) -> None:
        """Move to ``q`` [rad] at once."""
        self.q = q
        self.commands += 1

    def stop(self) -> None:
        """Nothing to do: a kinematic robot is where it was commanded."""

    def gripper(self, width: float) -> None:
        """Record the gripper width [m]."""
        self.width = width

    def alert(self, on: bool, message: str) -> None:
        """Record the alert state."""
        self.alerting = on

    def close(self) -> None:
        """Nothing to release."""
