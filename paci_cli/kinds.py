"""What ``paci kinds`` lists: every registered kind of every plugin family, with its doc."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class KindInfo:
    """One registered kind, for ``paci kinds``."""

    family: str
    kind: str
    doc: str


def list_kinds() -> list[KindInfo]:
    """Every registered technique, behaviour, controller, robot, predictor, source, backend."""
    from paci_cli.backends import BACKENDS, backend_options, discover
    from paci_cli.behaviors import BEHAVIORS
    from paci_cli.controllers import CONTROLLERS
    from paci_cli.human.prediction import PREDICTORS
    from paci_cli.human.sources import SOURCES
    from paci_cli.robots import BUILTIN_ROBOTS
    from paci_cli.techniques import TECHNIQUES

    out: list[KindInfo] = []
    for family, registry in (
        ("technique", TECHNIQUES),
        ("behavior", BEHAVIORS),
        ("controller", CONTROLLERS),
        ("robot", BUILTIN_ROBOTS),
        ("predictor", PREDICTORS),
        ("source", SOURCES),
    ):
        out += [KindInfo(family, e.kind, e.doc) for e in registry]
    discover()
    for entry in BACKENDS:
        options = backend_options(entry.kind)
        listed = "; options: " + ", ".join(options) if options else ""
        out.append(KindInfo("backend", entry.kind, entry.doc.rstrip(".") + listed))
    return out
