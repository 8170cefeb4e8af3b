"""Robot backends: where the online loop's joint commands go.

Built-ins register here; other packages add backends through the ``paci.backends``
entry-point group (``name = "package.module:Class"``), read once when the registry is first
used, so a third-party backend needs no change to paci.
"""

from __future__ import annotations

from collections.abc import Mapping
from importlib.metadata import entry_points
from pathlib import Path
from typing import TYPE_CHECKING, Any

from paci_cli.backends.base import BackendContext, BackendKind, RobotBackend
from paci_cli.errors import BackendError, Diagnostic
from paci_cli.registry import Registry

if TYPE_CHECKING:
    from paci_cli.plan.model import Plan

ENTRY_POINT_GROUP = "paci.backends"

BACKENDS: Registry[type[BackendKind]] = Registry("backend")


def _doc(value: Any) -> str:
    return (getattr(value, "__doc__", None) or "").strip() or "(no description)"


def _register_builtins() -> None:
    from paci_cli.backends import edo, sim

    BACKENDS.register("sim", sim.SimBackend, _doc(sim.SimBackend))
    BACKENDS.register("edo", edo.EdoBackend, _doc(edo.EdoBackend))


_discovered: list[str] = []
_failures: dict[str, str] = {}


def discover() -> list[str]:
    """Register every ``paci.backends`` entry point not yet registered; return their names.

    An entry point that fails to load is remembered (its error shows when it is selected)
    rather than breaking every command.
    """
    for point in entry_points(group=ENTRY_POINT_GROUP):
        if point.name in BACKENDS or point.name in _failures:
            continue
        try:
            value = point.load()
        except Exception as exc:
            _failures[point.name] = f"{type(exc).__name__}: {exc}"
            continue
        if not callable(getattr(value, "from_options", None)):
            _failures[point.name] = f"{point.value} has no from_options(options, context)"
            continue
        BACKENDS.register(point.name, value, _doc(value))
        _discovered.append(point.name)
    return list(_discovered)


def backend_options(kind: str) -> dict[str, str]:
    """The options a backend takes (name → help)."""
    return dict(getattr(BACKENDS.get(kind), "OPTIONS", {}))


def create_backend(kind: str, options: Mapping[str, str], context: BackendContext) -> RobotBackend:
    """Create backend ``kind`` with ``--backend-option`` values.

    Raises:
        BackendError: unknown backend (with a did-you-mean), unknown option, a bad value, or
            an object that does not satisfy :class:`RobotBackend`.
    """
    if kind not in BACKENDS:  # built-in or found before: no entry point scan (~3 ms a run)
        discover()

    def problem(message: str, hint: str | None = None) -> BackendError:
        return BackendError(message, [Diagnostic("--backend", 0, 0, "run-option", message, hint)])

    if kind not in BACKENDS:
        if kind in _failures:
            raise problem(f"backend {kind!r} failed to load: {_failures[kind]}")
        suggestion = BACKENDS.suggest(kind)
        raise problem(
            f"unknown backend {kind!r}",
            f"did you mean {suggestion!r}?"
            if suggestion
            else f"backends: {', '.join(BACKENDS.kinds())} (paci kinds lists them)",
        )
    known = backend_options(kind)
    for name in options:
        if name not in known:
            from paci_cli.registry import did_you_mean

            close = did_you_mean(name, list(known))
            raise problem(
                f"backend {kind!r} has no option {name!r}",
                f"did you mean {close!r}?"
                if close
                else ("options: " + ", ".join(known) if known else "it takes no options"),
            )
    try:
        backend = BACKENDS.get(kind).from_options(options, context)
    except ValueError as exc:
        raise problem(f"backend {kind!r}: {exc}") from None
    if not isinstance(backend, RobotBackend):
        missing = [
            name
            for name in ("realtime", *(n for n in dir(RobotBackend) if not n.startswith("_")))
            if not hasattr(backend, name)
        ]
        raise problem(
            f"backend {kind!r} does not satisfy the backend contract",
            f"missing: {', '.join(missing)} (see docs/backends.md)",
        )
    return backend


_register_builtins()


def connect_backend(
    kind: str, options: Mapping[str, str], plan: Plan, out: Path | None
) -> RobotBackend:
    """Create backend ``kind`` for ``plan`` and connect it at the plan's home configuration.

    Raises:
        BackendError: as :func:`create_backend`, or the robot refused to start (it is closed).
    """
    import numpy as np

    limits = plan.robot.limits
    context = BackendContext(
        tuple(plan.robot.joint_names),
        tuple(limits.lower),
        tuple(limits.upper),
        tuple(limits.velocity),
        tuple(limits.acceleration),
        out,
    )
    backend = create_backend(kind, options, context)
    try:
        backend.connect(np.array(plan.robot.home))
    except BaseException:
        backend.close()
        raise
    return backend
