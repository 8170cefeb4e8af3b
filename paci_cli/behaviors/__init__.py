"""Robot behaviours (paper §5): cost-function switching logics, one module per kind."""

from __future__ import annotations

from paci_cli.behaviors.base import BehaviorSpec
from paci_cli.registry import Registry

BEHAVIORS: Registry[type[BehaviorSpec]] = Registry("behavior")


def _register_builtins() -> None:
    from paci_cli.behaviors import (
        human_contact,
        limited_time_stop,
        robot_trajectory_non_restrictive,
        robot_trajectory_restrictive,
        unlimited_time_stop,
    )

    for module in (
        limited_time_stop,
        unlimited_time_stop,
        robot_trajectory_non_restrictive,
        robot_trajectory_restrictive,
        human_contact,
    ):
        spec = module.Spec
        BEHAVIORS.register(spec.kind_name(), spec, spec.__doc__ or "")


_register_builtins()
