"""Another package adds a human source through the ``paci.sources`` entry-point group."""

from __future__ import annotations

from importlib.metadata import EntryPoint

import pytest

from paci_cli.human import sources
from paci_cli.human.sources.base import OpenedSource
from paci_cli.human.trace import trace_from_rows


class StillOperator:
    """still://: one operator standing still (a throwaway test source)."""

    needs_map = False
    live = False

    def claims(self, text: str) -> bool:
        return text.startswith("still://")

    def open(self, text, mapping, stale_after):
        rows = [(0.0, "p0/torso", (1.0, 0.0, 0.2, 1.0, 0.0, 0.7), 0.18, "")]
        return OpenedSource("still", text, trace=trace_from_rows(rows, text))


PLUGIN = StillOperator()


@pytest.fixture
def plugin(monkeypatch):
    import paci_cli.registry as registry

    point = EntryPoint("still", f"{__name__}:PLUGIN", "paci.sources")
    broken = EntryPoint("broken", "no.such.module:X", "paci.sources")
    monkeypatch.setattr(
        registry, "entry_points", lambda group: [point, broken] if group == "paci.sources" else []
    )
    fresh = registry.Registry("source", sources.ENTRY_POINT_GROUP, sources._accept)
    for entry in sources.SOURCES:
        fresh.register(entry.kind, entry.value, entry.doc)
    monkeypatch.setattr(sources, "SOURCES", fresh)
    fresh._discovered = False
    return fresh


def test_a_plugin_source_is_claimed_before_csv_and_opens(plugin):
    assert sources.source_kind("still://here") == "still"
    opened = sources.open_source("still://here")
    assert opened.trace is not None and opened.trace.people() == ["p0"]
    assert "broken" in plugin.failures and "broken" not in plugin.kinds()
    assert sources.source_kind("plain.csv") == "csv"
