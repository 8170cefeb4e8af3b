"""Held cycles at once: a robot held at rest beside an unchanged sensor sample (issue 14).

While the robot rests (:meth:`SegmentRun._rest`), the sensor gives the same sample and no
event is due, a control cycle differs from the one before only by its time: the same reading,
joints and distance, no guard, confirmation or end due, and in the segment only the stopped
time and delay grow, which the costs follow. :func:`fast_forward` counts how many of the next
cycles are such cycles and runs them at once: the statistics advance by the same float
additions, the backend gets the same command, and the observers are told of each cycle (one
by one, or all at once for those with a ``held`` method), so the results are those of full
cycles.

The count is exact. Every limit in time (the sample's window, an e-stop, the time limit, a
confirmation, a controller's own times) is a comparison monotone in the cycle's time
``k * step``, counted at its boundary by the comparison the cycle makes. No switch can come
while every challenger's cost stays above the active one's less the switching margin: the
costs are affine in the delay, so that holds in between when it holds with a margin at the
first and the last cycle; otherwise each cycle's costs are evaluated as the cycle would, the
same IEEE operations element by element.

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
from paci_cli.run.segment import (
    FAILURE_PENALTY,
    MIN_DISTANCE,
    SWITCH_DWELL,
    SWITCH_MARGIN,
    SegmentRun,
)

if TYPE_CHECKING:
    from paci_cli.kin.robot import FloatArray
    from paci_cli.run.loop import OnlineRun

MAX_HELD = 4096
"""Cycles looked ahead at once [-] (a longer hold is run in several goes)."""

CLEAR = 1e-9
"""Relative margin [-] by which the costs at both ends of a hold must clear a switch (float
rounding of a cost is ~1e-16 of its terms)."""


def fast_forward(run: OnlineRun, limit: int) -> int:
    """Run the held cycles from cycle ``run.k`` on at once, at most ``limit``; their number.

    Called after a cycle that rested without ending the run. Each cycle run here is counted
    as the loop counts one (``run.k``, the context's cycle, its cycle time). When an observer
    is told cycle by cycle (a recorder), each cycle also senses as a full one does — the same
    sample, whose successor the sensor then makes ahead — so no cycle's latency grows.
    """
    began = time.perf_counter()  # diagnostics only
    count = _held(run, min(limit, MAX_HELD))
    if count == 0:
        return 0
    segment = run.current
    step = run.step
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
    first = run.k
    context = run.context
    cycle_times = context.diagnostics.cycle_times
    context.diagnostics.held_cycles += count
    if each:
        for k in range(first, first + count):
            t = k * step
            run.sense(t)
            segment.hold(step, 1)
            run.k = context.cycle = k + 1  # as the loop counts a cycle that ended
            write(command.q, command.qd)
            for observer in each:
                observer.cycle(t, segment, distance, command)
            now = time.perf_counter()
            cycle_times.append(now - began)
            began = now
    else:
        segment.hold(step, count)
        run.k = context.cycle = first + count
        for _ in range(count):
            write(command.q, command.qd)
    if bulk:
        times = [k * step for k in range(first, first + count)]
        for held in bulk:
            held(times, segment, distance, command)
    if not each:
        cycle_times.extend([(time.perf_counter() - began) / count] * count)
    return count


def _bulk(observer: Any) -> Callable[..., None] | None:
    """An observer's ``held(times, segment, distance, command)``, or ``None`` (one by one).

    A live view's callback may have ``held(times, segment, distance)`` (the sweep's clock).
    """
    if isinstance(observer, LiveView):
        callback = getattr(observer.on_cycle, "held", None)
        if not callable(callback):
            return None
        told: Callable[..., None] = callback
        return lambda times, segment, distance, command: told(times, segment, distance)
    held = getattr(observer, "held", None)
    return held if callable(held) else None


def _held(run: OnlineRun, limit: int) -> int:
    """How many of the next cycles (at most ``limit``) are held ones, from the first."""
    segment = run.current
    options = run.options
    if (
        limit <= 0
        or not options.fast_forward
        or not run.context.shortcut_rest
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
    k, step = run.k, run.step
    if not k * step >= first:
        return 0
    end = min(until, run.first_estop, run.max_time)  # the guard's e-stop, advance's time limit
    if segment.is_wait and not segment.confirmed:
        after = options.confirm_after
        if after is not None:  # confirm() ends the wait once t >= start + after - 1e-9
            end = min(end, run.segment_start + after - 1e-9)
        elif run.pending_confirms:  # ... or once the next confirm's time <= t
            end = min(end, run.pending_confirms[0])
        else:
            return 0
    count = before(end, k, step, limit)  # t < end, i.e. none of those comparisons true yet
    return _segment_holds(segment, k, count, step) if count else 0


def before(end: float, k: int, step: float, limit: int) -> int:
    """How many of the cycles k, k + 1, ... (at most ``limit``) have ``j * step < end``.

    ``j * step`` grows with j, so the count is where the comparison turns false: estimated,
    then settled by the comparison itself on both sides of the boundary.
    """
    if not end > k * step:
        return 0
    if math.isinf(end):
        return limit
    count = min(limit, max(0, math.ceil((end - k * step) / step)))
    while count > 0 and not (k + count - 1) * step < end:
        count -= 1
    while count < limit and (k + count) * step < end:
        count += 1
    return count


def times_of(first: int, count: int, step: float) -> FloatArray:
    """The times [s] of ``count`` cycles from cycle ``first`` on: ``k * step``, as the loop's."""
    return cast("FloatArray", np.arange(first, first + count) * step)


def _segment_holds(segment: SegmentRun, k: int, count: int, step: float) -> int:
    """How many of the ``count`` cycles from cycle ``k`` on ``segment`` keeps held.

    Counted from the first: no switch due, the active controller resting
    (:meth:`Controller.rests`).
    """
    controller = segment.controllers[segment.active_name]
    blocked = controller.blocked
    if segment.failsafe or (blocked and not segment.obstacle_stopped):
        return 0  # the first held cycle reports the stop through the full step
    delay = segment.stats.delay
    delays = [delay]
    if blocked:  # the same additions as the cycles' ``stats.delay += dt``
        for _ in range(count - 1):
            delay += step
            delays.append(delay)
    else:
        delays *= count
    times = times_of(k, count, step)
    if not controller.committed and not _clear(segment, delays[0], delays[-1]):
        count = _no_switch(segment, times, delays)
    return controller.rests(times[:count], segment.sensed, delays[:count]) if count else 0


def _clear(segment: SegmentRun, first: float, last: float) -> bool:
    """True when no switch can come at any delay between ``first`` and ``last`` [s].

    A switch needs a challenger cheaper than ``current - (SWITCH_MARGIN·|current| + 0.01)``.
    Each cost, ``(C_base + C_dist/d) + C_delay·delay + penalty`` with the first and last terms
    the same floats every cycle, is affine in the delay, and so is that bound while the active
    cost keeps its sign: when every challenger clears it at both ends by ``CLEAR`` of the
    terms' size, it clears it in between, with far more room than any cycle's rounding.
    """
    distance = segment.sensed
    floor = MIN_DISTANCE if distance < MIN_DISTANCE else distance  # as SegmentRun._evaluate
    inverse = 0.0 if math.isinf(distance) else 1.0 / floor
    failures = segment.failures
    active_name = segment.active_name
    terms = [
        (name == active_name, base + dist * inverse, per, FAILURE_PENALTY * failures.get(name, 0))
        for name, base, dist, per in segment.table
    ]
    if sum(active for active, _, _, _ in terms) != 1 or len(terms) != len(segment.costs):
        return False  # the active one outside the table, or a controller twice in it
    span = max(abs(first), abs(last))
    room = CLEAR * (1.0 + sum(abs(a) + abs(p) * span + abs(f) for _, a, p, f in terms))
    positive = None
    for delay in (first, last):
        costs = [(active, a + p * delay + f) for active, a, p, f in terms]
        current = next(c for active, c in costs if active)
        if not all(math.isfinite(c) for _, c in costs) or not abs(current) > room:
            return False
        if positive is not None and positive != (current > 0):
            return False
        positive = current > 0
        bound = current - (SWITCH_MARGIN * abs(current) + 0.01)
        if any(not c - bound > room for active, c in costs if not active):
            return False
    return True


def _no_switch(segment: SegmentRun, times: FloatArray, delays: list[float]) -> int:
    """How many of the cycles at ``times`` [s], from the first, :meth:`_challenger` lets be.

    :meth:`SegmentRun._evaluate` and :meth:`SegmentRun._challenger` on every cycle's delay
    [s] at once: the same IEEE operations in the same order, element by element.
    """
    table = segment.table
    names = [name for name, _, _, _ in table]
    if segment.active_name not in names or len(set(names)) != len(names):
        return 0
    distance = segment.sensed
    floor = MIN_DISTANCE if distance < MIN_DISTANCE else distance
    inverse = 0.0 if math.isinf(distance) else 1.0 / floor
    failures = segment.failures
    constant = np.array([[base + dist * inverse] for _, base, dist, _ in table])
    per_delay = np.array([[per] for _, _, _, per in table])
    penalty = np.array([[FAILURE_PENALTY * failures.get(name, 0)] for name in names])
    costs = constant + per_delay * np.array(delays)[None, :] + penalty
    if not np.isfinite(costs).all():
        return 0
    controller = segment.controllers[segment.active_name]
    best = costs.argmin(axis=0)
    active = names.index(segment.active_name)
    current = costs[active]
    cheapest = costs[best, np.arange(len(times))]
    kept = (best == active) | ((times - segment.active_since) < SWITCH_DWELL)
    if controller.blocked:
        reacts = np.array([segment.controllers[name].reacts for name in names])
        kept |= ~reacts[best]
    kept |= cheapest >= current - (SWITCH_MARGIN * np.abs(current) + 0.01)
    return leading(kept)
