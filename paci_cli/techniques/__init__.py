"""Offline planning techniques (paper Table 1): one module per kind, registered here.

Each module defines the model of its ``plan:`` block (the ``technique`` field is the
discriminator). The compiler (``paci_cli.compile``) plans each kind.
"""

from __future__ import annotations

from paci_cli.registry import Registry
from paci_cli.techniques.base import TechniqueSpec

TECHNIQUES: Registry[type[TechniqueSpec]] = Registry("technique")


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
