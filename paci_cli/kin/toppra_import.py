"""toppra, imported without the matplotlib and scipy.interpolate it loads and paci does not use.

``import toppra`` imports ``matplotlib.pyplot`` (about 0.3 s of CPU) for plotting methods, and
``scipy.interpolate`` (about 0.25 s beyond ``scipy.linalg``) for its interpolators (and
``scipy.sparse`` for a solver paci does not use); paci retimes
along its own spline (:mod:`paci_cli.kin.spline`) and never plots with toppra, and together they
were half of a cold ``paci compile``. :func:`import_toppra` imports toppra while those modules
are stand-ins, then takes the stand-ins out of ``sys.modules``: what toppra took from them loads
the real module on first use (so all of toppra still works), and every other importer gets the
real package.
"""

from __future__ import annotations

import importlib
import sys
import threading
import types
from typing import Any

_LOCK = threading.Lock()


def _real(module: str) -> Any:
    real = importlib.import_module(module)
    if isinstance(real, _StandIn):  # asked for during toppra's own import: not available
        raise ImportError(f"{module} is standing in while toppra is imported")
    return real


class _Deferred:
    """A name taken from a stand-in: the real object, loaded when it is first used."""

    def __init__(self, module: str, name: str) -> None:
        self._module = module
        self._name = name

    def _target(self) -> Any:
        return getattr(_real(self._module), self._name)

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return self._target()(*args, **kwargs)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        return getattr(self._target(), name)


class _StandIn(types.ModuleType):
    """A module whose every name is :class:`_Deferred` to the real module of its name."""

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        return _Deferred(self.__name__, name)


def _stand_ins() -> dict[str, types.ModuleType]:
    """Stand-ins for the modules toppra imports and paci does not use, not imported yet."""
    out: dict[str, types.ModuleType] = {}
    if "matplotlib" not in sys.modules:
        package = _StandIn("matplotlib")
        package.__path__ = []  # a package: the import system accepts its submodule
        pyplot = _StandIn("matplotlib.pyplot")
        package.pyplot = pyplot  # type: ignore[attr-defined]
        out.update({"matplotlib": package, "matplotlib.pyplot": pyplot})
    for name in ("scipy.interpolate", "scipy.sparse"):  # scipy.sparse: for toppra's ECOS wrapper
        if name not in sys.modules:
            out[name] = _StandIn(name)
    return out


def import_toppra() -> Any:
    """The ``toppra`` module, imported (once) without matplotlib and scipy.interpolate."""
    module = sys.modules.get("toppra")
    if module is not None:
        return module
    with _LOCK:
        if "toppra" in sys.modules:
            return sys.modules["toppra"]
        import scipy  # noqa: F401  # the real package, parent of the scipy.interpolate stand-in

        stand_ins = _stand_ins()
        sys.modules.update(stand_ins)
        try:
            return importlib.import_module("toppra")
        finally:
            for name, stand_in in stand_ins.items():
                if sys.modules.get(name) is stand_in:
                    del sys.modules[name]
