"""The simulated backend: a kinematic robot that is exactly where it was commanded."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

import numpy as np

from paci_cli.backends.base import BackendContext, JointFeedback
from paci_cli.kin.robot import FloatArray


class SimBackend:
    """Kinematic simulation: the commanded position is the measured one; simulated clock."""

    OPTIONS: ClassVar[dict[str, str]] = {}
    realtime = False

    def __init__(self) -> None:
        self.q: FloatArray = np.zeros(0)
        self.width: float | None = None
        self.alerting = False
        self.commands = 0

    @classmethod
    def from_options(cls, options: Mapping[str, str], context: BackendContext) -> SimBackend:
        """A fresh simulation (it takes no options)."""
        if options:
            raise ValueError(f"the sim backend takes no options (got {', '.join(options)})")
        return cls()

    def connect(self, q: FloatArray) -> None:
        """Nothing to connect."""

    def start(self, q: FloatArray) -> None:
        """Place the robot at ``q`` [rad]."""
        self.q = np.array(q, dtype=float)

    def read_state(self) -> FloatArray:
        """The configuration last commanded [rad]."""
        return self.q

    def read_feedback(self) -> JointFeedback:
        """The configuration last commanded, stamped with the number of commands."""
        return JointFeedback(self.q, float(self.commands), 0.0)

    def fault(self) -> str | None:
        """A simulation never faults."""
        return None

    def write_command(self, q: FloatArray, qd: FloatArray) -> None:
        """Move to ``q`` [rad] at once."""
        self.q = q
        self.commands += 1

    def ready(self) -> bool:
        """Always: a kinematic robot is where it was commanded."""
        return True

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
