"""Held cycles at once: a robot held at rest beside an unchanged sensor sample (issue 14).

While the robot rests (:meth:`SegmentRun._rest`), the sensor gives the same sample and no
event is due, a control cycle differs from the one before only by its time: the same reading,
joints and distance, no guard, confirmation or end due, and in the segment only the stopped
time and delay grow, which the costs follow. :func:`fast_forward` counts how many of the next
cycles are such cycles — by the comparisons the cycles themselves make, on each cycle's own
time and delay — and runs them at once: the statistics advance by the same float additions,
the backend gets the same command, and the observers are told each cycle (one by one, or all
at once for those with a ``held`` method), so the run's results are those of full cycles.

The cycles left to :meth:`OnlineRun.cycle`: a new sensor sample, a switch or a controller's
own change (a resume dwell, a planning attempt's latency or back-off ending), an e-stop, a
confirmation, the run's time limit, and every cycle of a backend other than the kinematic
simulation or of a live sensor.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from paci_cli.backends.sim import SimBackend
from paci_cli.controllers.base import leading
from paci_cli.run.observers import LiveView

if TYPE_CHECKING:
    from paci_cli.kin.robot import FloatArray
    from paci_cli.run.loop import OnlineRun

MAX_HELD = 4096
"""Cycles looked ahead at once [-] (a longer hold is run in several goes)."""


def fast_forward(run: OnlineRun, limit: int) -> int:
    """Run the held cycles from cycle ``run.k`` on at once, at most ``limit``; their number.

    Called after a cycle ended without ending the run. Each cycle run here is recorded as
    the loop records a cycle (``run.k``, the context's cycle count, a cycle time: the time
    spent here shared between them).
    """
    began = time.perf_counter()  # diagnostics only
    count = _held(run, min(limit, MAX_HELD))
    if count == 0:
        return 0
    segment = run.current
    times = cycle_times(run.k, count, run.step)
    distance = segment.sensed
    command = segment.follower.last
    write = run.backend.write_command
    bulk: list[Callable[..., None]] = []
    each: list[Any] = []
    for observer in run.observers:
        held = _bulk(observer)
        if held is None:
            each.append(observer)
        else:
            bulk.append(held)
    listed = times.tolist()
    if each:
        for t in listed:
            segment.hold(run.step, 1)
            write(command.q, command.qd)
            for observer in each:
                observer.cycle(t, segment, distance, command)
    else:
        segment.hold(run.step, count)
        for _ in range(count):
            write(command.q, command.qd)
    for held in bulk:
        held(listed, segment, distance, command)
    run.k += count
    run.context.cycle = run.k
    run.context.diagnostics.held_cycles += count
    share = (time.perf_counter() - began) / count
    run.context.diagnostics.cycle_times.extend([share] * count)
    return count


def cycle_times(first: int, count: int, step: float) -> FloatArray:
    """The times [s] of ``count`` cycles from cycle ``first`` on: ``k * step``, as the loop's."""
    return cast("FloatArray", np.arange(first, first + count) * step)


def _bulk(observer: Any) -> Callable[..., None] | None:
    """An observer's ``held(times, segment, distance, command)``, or ``None`` (one by one).

    A live view's callback may have ``held(times, segment, distance)`` (the sweep's clock).
    """
    if isinstance(observer, LiveView):
        bulk: Callable[..., None] | None = getattr(observer.on_cycle, "held", None)
        if bulk is None:
            return None
        return lambda times, segment, distance, command: bulk(times, segment, distance)
    held = getattr(observer, "held", None)
    return held if callable(held) else None


def _held(run: OnlineRun, limit: int) -> int:
    """How many of the next cycles (at most ``limit``) are held ones, from the first."""
    segment = run.current
    options = run.options
    if (
        limit <= 0
        or not options.shortcut_rest
        or not options.fast_forward
        or run.failsafe_reason is not None
        or run.predicted is not None
        or segment.rested != run.k - 1
        or type(run.backend) is not SimBackend
        or getattr(run.sensor, "realtime", False)
        or not run.alarm.steady(segment, segment.sensed)
    ):
        return 0
    window = getattr(run.sensor, "held", None)
    if window is None:
        return 0
    first, until = window()
    step = run.step
    now = run.k * step
    end = min(until, run.first_estop, run.max_time)
    confirm = None
    if segment.is_wait and not segment.confirmed:
        after = options.confirm_after
        if after is not None:
            confirm = run.segment_start + after - 1e-9
        elif run.pending_confirms:
            confirm = run.pending_confirms[0]
        else:
            return 0
        end = min(end, confirm)
    ahead = limit if math.isinf(end) else min(limit, max(0, math.ceil((end - now) / step) + 1))
    if ahead == 0:
        return 0
    times = cycle_times(run.k, ahead, step)
    kept = (times >= first) & (times < until) & (times < run.first_estop)
    kept &= ~(times >= run.max_time)
    if confirm is not None:
        kept &= ~(times >= confirm)
    count = leading(kept)
    return segment.holds(times[:count], step) if count else 0
