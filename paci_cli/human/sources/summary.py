"""``paci trace show``: what a human source holds — people, parts, rate, gaps, departures."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from paci_cli.human.trace import HumanTrace, person_of, trace_rows

GAP_FACTOR = 2.5
"""A pause longer than this many sampling periods is listed as a gap."""
MAX_GAPS = 20
"""Most gaps listed."""


@dataclass(frozen=True)
class PersonSummary:
    """One person: parts, first and last time on the scene [s], departures."""

    name: str
    parts: tuple[str, ...]
    first: float
    last: float
    leaves: int


@dataclass(frozen=True)
class Gap:
    """A part not refreshed from ``start`` to ``end`` [s] while on the scene."""

    part: str
    start: float
    end: float


@dataclass
class SourceSummary:
    """The summary of a source.

    Attributes:
        source: what the user named.
        kind: the source kind (csv, rosbag, rosbridge).
        rows: trace rows (geometry and events).
        duration: last time stamp [s].
        rate: median rows per second of a part [Hz] (0 without repeated rows).
        people: per person.
        gaps: pauses longer than :data:`GAP_FACTOR` periods.
        events: counts of confirm / estop events.
        details: what the source reported (topic, type, messages).
    """

    source: str
    kind: str
    rows: int
    duration: float
    rate: float
    people: list[PersonSummary]
    gaps: list[Gap]
    events: dict[str, int]
    details: dict[str, Any] = field(default_factory=dict)

    @property
    def parts(self) -> int:
        """Number of parts over all people."""
        return sum(len(p.parts) for p in self.people)

    def to_json(self) -> dict[str, Any]:
        """A JSON-serialisable dictionary."""
        return {
            "source": self.source,
            "kind": self.kind,
            "rows": self.rows,
            "duration": self.duration,
            "rate": self.rate,
            "people": [
                {
                    "name": p.name,
                    "parts": list(p.parts),
                    "first": p.first,
                    "last": p.last,
                    "leaves": p.leaves,
                }
                for p in self.people
            ],
            "gaps": [{"part": g.part, "start": g.start, "end": g.end} for g in self.gaps],
            "events": self.events,
            "details": self.details,
        }

    def lines(self) -> list[str]:
        """The summary as text lines."""
        out = [
            f"{self.source} ({self.kind}): {self.rows} rows over {self.duration:.3f} s, "
            f"{self.rate:.3g} Hz per part, {len(self.people)} people, {self.parts} parts"
        ]
        out += [f"  {k}: {v}" for k, v in self.details.items()]
        for p in self.people:
            label = p.name or "(unnamed)"
            out.append(
                f"  person {label}: {', '.join(p.parts)}; on the scene {p.first:.3f}–{p.last:.3f} s"
                + (f", left {p.leaves} time(s)" if p.leaves else "")
            )
        if self.events:
            out.append("  events: " + ", ".join(f"{k} ×{v}" for k, v in self.events.items()))
        out.append(f"  gaps (> {GAP_FACTOR:g} periods): {len(self.gaps)}")
        out += [f"    {g.part}: {g.start:.3f}–{g.end:.3f} s" for g in self.gaps[:MAX_GAPS]]
        return out


def summarize(trace: HumanTrace, kind: str, details: dict[str, Any] | None = None) -> SourceSummary:
    """Summarise a trace (any source's: a recorded file or what a live source sent)."""
    periods: list[float] = []
    for track in trace.parts.values():
        times = np.array(track.times)
        present = np.array(track.radii) > 0
        steps = np.diff(times)[present[:-1]] if len(times) > 1 else np.zeros(0)
        periods += [float(s) for s in steps if s > 0]
    period = float(np.median(periods)) if periods else 0.0
    gaps: list[Gap] = []
    people: dict[str, dict[str, Any]] = {}
    for name, track in trace.parts.items():
        person = people.setdefault(
            person_of(name), {"parts": [], "first": np.inf, "last": -np.inf, "leaves": 0}
        )
        person["parts"].append(name.rpartition("/")[2])
        person["first"] = min(person["first"], track.times[0])
        person["last"] = max(person["last"], track.times[-1])
        person["leaves"] = max(person["leaves"], sum(1 for r in track.radii if r <= 0))
        for k in range(1, len(track.times)):
            step = track.times[k] - track.times[k - 1]
            if period > 0 and track.radii[k - 1] > 0 and step > GAP_FACTOR * period:
                gaps.append(Gap(name, track.times[k - 1], track.times[k]))
    gaps.sort(key=lambda g: (g.start, g.part))
    events: dict[str, int] = {}
    for event in trace.events:
        events[event.kind] = events.get(event.kind, 0) + 1
    return SourceSummary(
        source=trace.source,
        kind=kind,
        rows=len(trace_rows(trace)),
        duration=round(trace.duration, 6),
        rate=round(1.0 / period, 3) if period > 0 else 0.0,
        people=[
            PersonSummary(
                name, tuple(p["parts"]), float(p["first"]), float(p["last"]), int(p["leaves"])
            )
            for name, p in people.items()
        ],
        gaps=gaps,
        events=events,
        details=dict(details or {}),
    )
