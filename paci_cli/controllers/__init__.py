"""High-level controllers (paper §5, Table 1), one module per kind.

A behaviour names the controllers it switches between; ``fail_safe`` overrides all of them on an
emergency. The registry maps each kind to its class.
"""

from __future__ import annotations

from paci_cli.controllers.base import Controller
from paci_cli.registry import Registry


def _accept(name: str, value: type[Controller]) -> str | None:
    if not (isinstance(value, type) and issubclass(value, Controller)):
        return f"{value!r} is not a paci_cli.controllers.base.Controller"
    if value.kind != name:
        return f"the entry point is named {name!r} but the controller's kind is {value.kind!r}"
    return None


CONTROLLERS: Registry[type[Controller]] = Registry("controller", "paci.controllers", _accept)


def _register_builtins() -> None:
    from paci_cli.controllers.alert import Alert
    from paci_cli.controllers.allowed_contact import AllowedContact
    from paci_cli.controllers.fail_safe import FailSafe
    from paci_cli.controllers.reconnect import Reconnect
    from paci_cli.controllers.replan import Replan
    from paci_cli.controllers.stop_and_go import StopAndGo

    for cls in (StopAndGo, Replan, Reconnect, Alert, AllowedContact, FailSafe):
        CONTROLLERS.register(cls.kind, cls, cls.__doc__ or "")


_register_builtins()
