"""Offline planning techniques (paper Table 1): one module per kind, registered here.

Each module defines the model of its ``plan:`` block (the ``technique`` field is the
discriminator). The compiler (``paci_cli.compile``) plans each kind.
"""

from __future__ import annotations

from paci_cli.registry import Registry
from paci_cli.techniques.base import TechniqueSpec


def _accept(name: str, value: type[TechniqueSpec]) -> str | None:
    if not (isinstance(value, type) and issubclass(value, TechniqueSpec)):
        return f"{value!r} is not a paci_cli.techniques.base.TechniqueSpec"
    if value.kind_name() != name:
        kind = value.kind_name()
        return f"the entry point is named {name!r} but the technique's kind is {kind!r}"
    if value.plan is TechniqueSpec.plan:
        return f"technique {name!r} does not implement plan(job)"
    return None


TECHNIQUES: Registry[type[TechniqueSpec]] = Registry("technique", "paci.techniques", _accept)


def _register_builtins() -> None:
    from paci_cli.techniques import (
        human_occupancy_volumes,
        relevant_trajectory,
        tool_operation,
        user_defined,
    )

    for module in (user_defined, human_occupancy_volumes, relevant_trajectory, tool_operation):
        spec = module.Spec
        TECHNIQUES.register(spec.kind_name(), spec, spec.__doc__ or "")


_register_builtins()
