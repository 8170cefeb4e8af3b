"""Robot behaviours (paper §5): cost-function switching logics, one module per kind."""

from __future__ import annotations

from paci_cli.behaviors.base import BehaviorSpec
from paci_cli.registry import Registry


def _accept(name: str, value: type[BehaviorSpec]) -> str | None:
    from paci_cli.controllers import CONTROLLERS

    if not (isinstance(value, type) and issubclass(value, BehaviorSpec)):
        return f"{value!r} is not a paci_cli.behaviors.base.BehaviorSpec"
    if value.kind_name() != name:
        return (
            f"the entry point is named {name!r} but the behaviour's kind is {value.kind_name()!r}"
        )
    unknown = [c for c in value.controllers if c not in CONTROLLERS]
    if unknown:
        return f"behaviour {name!r} uses unknown controller(s): {', '.join(unknown)}"
    if set(value.default_costs) != set(value.controllers):
        return f"behaviour {name!r} needs a default cost for each of its controllers"
    return None


BEHAVIORS: Registry[type[BehaviorSpec]] = Registry("behavior", "paci.behaviors", _accept)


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
