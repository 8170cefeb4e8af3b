"""The OMPL geometric planners a task file may name.

These are exactly the planners the ompl 2.x wheel exposes in ``ompl.geometric`` (a test checks
this list against the installed wheel), kept here as data so ``paci validate`` never imports ompl.
"""

from __future__ import annotations

import typing
from typing import Literal

PlannerName = Literal[
    "RRT",
    "RRTConnect",
    "RRTstar",
    "InformedRRTstar",
    "SORRTstar",
    "AORRTC",
    "PRM",
    "PRMstar",
    "BITstar",
    "FMT",
    "BFMT",
    "KPIECE1",
    "BKPIECE1",
    "LBKPIECE1",
]

PLANNERS: tuple[str, ...] = typing.get_args(PlannerName)

OPTIMIZING_PLANNERS = frozenset(
    {"RRTstar", "InformedRRTstar", "SORRTstar", "AORRTC", "PRMstar", "BITstar", "FMT", "BFMT"}
)
"""Planners that use their whole time budget to improve the path."""
