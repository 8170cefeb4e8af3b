"""toppra, imported without the matplotlib it loads for its plotting helpers.

``import toppra`` imports ``matplotlib.pyplot`` (about 0.3 s of CPU, a quarter of a cold
``paci compile``) for plotting methods paci never calls. :func:`import_toppra` imports it
while ``matplotlib`` and ``matplotlib.pyplot`` are stand-ins that import the real modules on
first use, then takes the stand-ins out of ``sys.modules``: toppra's own plotting still works if
anyone calls it, and every other importer of matplotlib gets the real package.
"""

from __future__ import annotations

import importlib
import sys
import threading
import types
from typing import Any

_LOCK = threading.Lock()
_STAND_INS = ("matplotlib", "matplotlib.pyplot")


class _OnFirstUse(types.ModuleType):
    """A module that imports the real one of its name when an attribute is first asked for."""

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        real = importlib.import_module(self.__name__)
        if real is self:  # still standing in (during toppra's own import): nothing to give
            raise AttributeError(name)
        return getattr(real, name)


def import_toppra() -> Any:
    """The ``toppra`` module, imported (once) without importing matplotlib."""
    module = sys.modules.get("toppra")
    if module is not None:
        return module
    with _LOCK:
        if "toppra" in sys.modules or any(name in sys.modules for name in _STAND_INS):
            return importlib.import_module("toppra")
        package = _OnFirstUse("matplotlib")
        package.__path__ = []  # a package: the import system accepts its submodule
        pyplot = _OnFirstUse("matplotlib.pyplot")
        package.pyplot = pyplot  # type: ignore[attr-defined]
        stand_ins = {"matplotlib": package, "matplotlib.pyplot": pyplot}
        sys.modules.update(stand_ins)
        try:
            return importlib.import_module("toppra")
        finally:
            for name, stand_in in stand_ins.items():
                if sys.modules.get(name) is stand_in:
                    del sys.modules[name]
