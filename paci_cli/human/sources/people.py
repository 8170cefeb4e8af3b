"""Tracked people: joint frames → capsule rows of paci's trace, arrivals and departures.

A person present in a frame has each part whose joints the frame holds refreshed (a capsule in
the robot base frame, through the map's transform); a part whose joints are missing keeps its
last pose and ages (a stale part is a sensor fault). A person who leaves — taken off by the
message (marker DELETE / DELETEALL) or, for messages that list everyone (MarkerArray,
PoseArray), no longer in it — gets a ``leave`` row per part: not sensed, and not a fault.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from paci_cli.human.sources.mapping import SensingMap
from paci_cli.human.sources.messages import Frame
from paci_cli.human.trace import MAX_COORDINATE, PERSON_SEPARATOR

Row = tuple[float, str, tuple[float, ...], float, str]
"""A trace row: (time [s], part, (x1, y1, z1, x2, y2, z2) [m], radius [m], event)."""
TIME_DIGITS = 3
"""Times are kept to the millisecond (as the CSV writes them)."""
COORDINATE_DIGITS = 4
"""Positions are kept to 0.1 mm (as the CSV writes them)."""
MAX_PEOPLE = 32
"""Most people tracked at once."""


class FrameProblem(ValueError):
    """A frame that cannot become capsules (a position beyond reach, too many people)."""


class Capsule(NamedTuple):
    """One part as sensed: its ends [m] and radius [m] in the base frame, at ``time`` [s]."""

    time: float
    coords: tuple[float, ...]
    radius: float


class PeopleTracker:
    """Turns a stream of frames into trace rows; keeps who is on the scene.

    Args:
        mapping: the sensing map (parts, transform).
    """

    def __init__(self, mapping: SensingMap) -> None:
        self.mapping = mapping
        self.origin: float | None = None
        """Stamp of the first frame [s]: trace time 0."""
        self.present: dict[str, dict[str, Capsule]] = {}
        """Person → part → last capsule, for the people on the scene."""
        self.last_time = 0.0
        self.reordered = 0
        """Frames whose stamp went back (kept at the previous time)."""

    def time_of(self, stamp: float) -> float:
        """Trace time [s] of a tracker stamp [s] (0 at the first frame; never going back)."""
        if self.origin is None:
            self.origin = stamp
        t = round(stamp - self.origin, TIME_DIGITS)
        if t < self.last_time:
            self.reordered += 1
            t = self.last_time
        self.last_time = t
        return t

    def _leave(self, t: float, person: str, rows: list[Row]) -> None:
        for part in self.present.pop(person, {}):
            rows.append((t, f"{person}{PERSON_SEPARATOR}{part}", (), 0.0, "leave"))

    def update(self, frame: Frame, stamp: float) -> list[Row]:
        """The rows of one frame at tracker time ``stamp`` [s] (the frame's own, or a fallback).

        Raises:
            FrameProblem: a part beyond reach of the robot base, or too many people.
        """
        t = self.time_of(stamp)
        rows: list[Row] = []
        going = set(self.present) if frame.clear else set(frame.left)
        if frame.complete:
            going |= set(self.present) - set(frame.people)
        for person in sorted(going):
            self._leave(t, person, rows)
        if len(frame.people) > MAX_PEOPLE:
            raise FrameProblem(f"{len(frame.people)} people: paci tracks at most {MAX_PEOPLE}")
        for person, joints in frame.people.items():
            if PERSON_SEPARATOR in person or "," in person:
                raise FrameProblem(f"person name {person!r} may not hold '/' or ','")
            parts = self._capsules(person, joints, t)
            if parts:
                self.present.setdefault(person, {}).update(parts)
                for part, capsule in parts.items():
                    name = f"{person}{PERSON_SEPARATOR}{part}"
                    rows.append((t, name, capsule.coords, capsule.radius, ""))
        return rows

    def _capsules(
        self, person: str, joints: dict[str, tuple[float, float, float]], t: float
    ) -> dict[str, Capsule]:
        out: dict[str, Capsule] = {}
        for spec in self.mapping.parts:
            end_name = spec.end if spec.end is not None else spec.start
            if spec.start not in joints or end_name not in joints:
                continue
            points = self.mapping.to_base(np.array([joints[spec.start], joints[end_name]]))
            if not np.all(np.abs(points) <= MAX_COORDINATE):
                raise FrameProblem(
                    f"{person}'s {spec.name} lies beyond {MAX_COORDINATE:g} m of the robot base "
                    "(check the map's transform and the tracker's units: metres)"
                )
            coords = tuple(round(float(c), COORDINATE_DIGITS) for c in points.reshape(6))
            out[spec.name] = Capsule(t, coords, spec.radius)
        return out


def fallback_stamp(frame: Frame, received: float, offset: float | None) -> tuple[float, float]:
    """The frame's stamp [s], and the offset stamp − arrival [s].

    A frame without a stamp (nobody in it) gets its arrival mapped to the tracker's clock by
    the last known offset.
    """
    if not math.isnan(frame.stamp):
        return frame.stamp, frame.stamp - received
    return received + (offset if offset is not None else 0.0), offset or 0.0
