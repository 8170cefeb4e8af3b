"""Robot backends: where the online loop's joint commands go."""

from __future__ import annotations

from paci_cli.backends.base import RobotBackend
from paci_cli.registry import Registry

BACKENDS: Registry[type[RobotBackend]] = Registry("backend")


def _register_builtins() -> None:
    from paci_cli.backends import sim

    BACKENDS.register("sim", sim.SimBackend, sim.SimBackend.__doc__ or "")


_register_builtins()
