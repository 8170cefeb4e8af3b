from __future__ import annotations

import functools

import pytest

from paci_cli.edo.emulator import Emulator


@pytest.fixture
def emulator():
    """A calibrated e.DO on 127.0.0.1; stopped (like a power cut) after the test."""
    started: list[Emulator] = []

    def make(**flags) -> Emulator:
        em = Emulator(**flags)
        em.start()
        started.append(em)
        return em

    yield make
    for em in started:
        em.stop()


@functools.cache
def segment_plan_file(first: str, last: str | None = None):
    """The example plan cut to segments first..last, starting (home) where ``first`` starts."""
    import tempfile
    from pathlib import Path

    from paci_cli.plan.io import write_plan
    from tests.run.helpers import example_plan

    plan, _ = example_plan()
    ids = [s.id for s in plan.segments]
    a, b = ids.index(first), ids.index(last or first)
    segments = [s.model_copy(update={"index": i}) for i, s in enumerate(plan.segments[a : b + 1])]
    robot = plan.robot.model_copy(update={"home": list(segments[0].trajectory.q[0])})
    cut = plan.model_copy(update={"segments": segments, "robot": robot})
    out = Path(tempfile.mkdtemp()) / f"{first}.plan.json"
    write_plan(cut, out)
    return out
