"""The ``csv`` source: paci's own trace file (docs/trace-format.md), the default kind."""

from __future__ import annotations

from pathlib import Path

from paci_cli.human.sources.base import OpenedSource
from paci_cli.human.sources.mapping import SensingMap


class CsvSource:
    """paci's CSV trace: capsules in the robot base frame, one row per part per time."""

    needs_map = False
    live = False

    def claims(self, text: str) -> bool:
        """Every plain path that no other kind claims (the trace is paci's default input)."""
        return "://" not in text

    def open(
        self, text: str, mapping: SensingMap | None, stale_after: float | None
    ) -> OpenedSource:
        """Read and validate the trace file."""
        from paci_cli.human.trace import load_trace

        return OpenedSource("csv", text, trace=load_trace(Path(text), text))


SOURCE = CsvSource()
