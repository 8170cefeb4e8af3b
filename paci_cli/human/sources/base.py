"""What a human source is: a plugin that claims ``--human`` values and opens them.

A *recorded* source (a CSV trace, a bag) gives a :class:`~paci_cli.human.trace.HumanTrace`,
sampled by the emulated sensor like every trace, so the same motion gives the same decisions
whatever file it came in. A *live* source (a rosbridge topic) gives a
:class:`~paci_cli.human.sensor.Sensor` itself; the loop then runs on the wall clock
(``realtime``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from paci_cli.human.sensor import Sensor
from paci_cli.human.sources.mapping import SensingMap
from paci_cli.human.trace import HumanTrace


@dataclass
class OpenedSource:
    """An opened ``--human`` source.

    Attributes:
        kind: the source kind (``csv``, ``rosbag``, ``rosbridge``).
        name: what the user wrote.
        trace: the recorded trace, or ``None`` for a live source.
        sensor: the live sensor, or ``None`` for a recorded source.
        details: what was read (topic, type, message count), for ``trace show``.
    """

    kind: str
    name: str
    trace: HumanTrace | None = None
    sensor: Sensor | None = None
    details: dict[str, Any] = field(default_factory=dict)


class SourceKind(Protocol):
    """A human source plugin (the ``paci.sources`` entry-point group)."""

    needs_map: bool
    """Whether the source needs ``--map`` (tracker joints → parts)."""
    live: bool
    """Whether it streams (a live sensor) rather than holds a recording."""

    def claims(self, text: str) -> bool:
        """Whether ``--human TEXT`` is this kind's (a URL scheme, a file suffix)."""
        ...

    def open(
        self, text: str, mapping: SensingMap | None, stale_after: float | None
    ) -> OpenedSource:
        """Open the source (``mapping`` is given when ``needs_map``).

        Raises:
            UserError: the source cannot be read or reached, or holds bad data (located).
        """
        ...


def as_path(text: str) -> Path:
    """A source's file path as the user wrote it."""
    return Path(text)
