"""Sensor emulation: sample a trace like a real sensor (rate, noise, latency, stale parts)."""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, replace
from typing import Any, NamedTuple, Protocol

import numpy as np

from paci_cli.human.trace import HumanTrace
from paci_cli.kin.collision import CapsuleSet

EMPTY = CapsuleSet(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0))


class SensorReading(NamedTuple):
    """What the robot knows of the human at one control cycle.

    Attributes:
        sample: sensor sample number (changes when a new sample arrives), -1 before the first.
        stamp: capture time of the sample [s].
        names: body part names, one per capsule.
        capsules: the parts as capsules in the base frame [m].
        fault: why the reading cannot be trusted (stale part, invalid value), or ``None``.
    """

    sample: int
    stamp: float
    names: tuple[str, ...]
    capsules: CapsuleSet
    fault: str | None


class Sensor(Protocol):
    """Anything that gives the latest reading at control time ``t`` [s].

    ``noise`` bounds how far a sensed capsule end may be from the true one [m] (0 for an
    exact source): the loop allows for it before it calls a detour's clearance violated.
    """

    noise: float

    def read(self, t: float) -> SensorReading:
        """The latest reading available at time ``t``."""
        ...


@dataclass(frozen=True, slots=True)
class SensorOptions:
    """Emulated sensor settings.

    Attributes:
        rate: samples per second [Hz] (zero-order hold between them).
        noise: half-width of the uniform noise on every coordinate [m].
        latency: delay from capture to availability [s].
        stale_after: a part whose trace rows stop for longer than this is a sensor fault [s];
            ``None`` disables the check.
        seed: seed of the noise.
    """

    rate: float = 5.0
    noise: float = 0.01
    latency: float = 0.0
    stale_after: float | None = None
    seed: int = 0

    def __post_init__(self) -> None:
        problems = []
        if not (math.isfinite(self.rate) and self.rate > 0):
            problems.append(f"rate {self.rate!r} Hz must be > 0")
        if not (math.isfinite(self.noise) and self.noise >= 0):
            problems.append(f"noise {self.noise!r} m must be >= 0")
        if not (math.isfinite(self.latency) and self.latency >= 0):
            problems.append(f"latency {self.latency!r} s must be >= 0")
        if self.stale_after is not None and not (
            math.isfinite(self.stale_after) and self.stale_after > 0
        ):
            problems.append(f"stale_after {self.stale_after!r} s must be > 0")
        if problems:
            raise ValueError("sensor options: " + "; ".join(problems))

    def with_seed(self, seed: int) -> SensorOptions:
        """The same settings with another noise seed (one per sweep execution)."""
        return replace(self, seed=seed)

    def settings(self) -> dict[str, float | None]:
        """Rate [Hz], noise [m], latency [s] and stale_after [s], without the seed."""
        return {
            "rate": self.rate,
            "noise": self.noise,
            "latency": self.latency,
            "stale_after": self.stale_after,
        }


OPTION_NAMES = {
    "rate": "--sensor-rate",
    "noise": "--sensor-noise",
    "latency": "--sensor-latency",
    "stale_after": "--stale-after",
}
"""The command-line option of each setting (``paci run`` and ``paci sweep`` share them)."""


def sensor_options(
    rate: float, noise: float, latency: float, stale_after: float | None, seed: int
) -> SensorOptions:
    """The sensor settings of the command line; a bad value is a located error.

    Args:
        rate: ``--sensor-rate`` [Hz].
        noise: ``--sensor-noise`` [m].
        latency: ``--sensor-latency`` [s].
        stale_after: ``--stale-after`` [s], or None.
        seed: ``--seed``.

    Raises:
        UserError: a value :class:`SensorOptions` refuses (one diagnostic per option).
    """
    from paci_cli.errors import Diagnostic, UserError

    try:
        return SensorOptions(rate, noise, latency, stale_after, seed)
    except ValueError as exc:
        problems = [p.strip() for p in str(exc).split(":", 1)[1].split(";")]
        raise UserError(
            str(exc),
            [
                Diagnostic(OPTION_NAMES[p.split()[0]], 0, 0, "run-option", f"sensor {p}")
                for p in problems
            ],
        ) from None


_Tables = dict[str, tuple[Any, Any, Any, Any]]
_TABLES: dict[int, tuple[HumanTrace, int, _Tables, tuple[_Tables, list[Any]]]] = {}


def _tables(trace: HumanTrace) -> tuple[_Tables, tuple[_Tables, list[Any]]]:
    """The trace's parts as arrays, and as Python lists for :meth:`EmulatedSensor._reading`.

    Made once per trace object (and again if its rows changed): every execution of a sweep
    samples the same trace. The cache keeps the trace alive beside its tables, so an id is
    never reused for another trace while its entry exists.
    """
    rows = sum(len(track.times) for track in trace.parts.values())
    cached = _TABLES.get(id(trace))
    if cached is not None and cached[0] is trace and cached[1] == rows:
        return cached[2], cached[3]
    tracks = {name: track.arrays() for name, track in trace.parts.items()}
    lists = (
        tracks,
        [(n, a.tolist(), b.tolist(), c.tolist(), d.tolist()) for n, (a, b, c, d) in tracks.items()],
    )
    if len(_TABLES) > 64:
        _TABLES.clear()
    _TABLES[id(trace)] = (trace, rows, tracks, lists)
    return tracks, lists


class EmulatedSensor:
    """Samples a :class:`HumanTrace` at ``rate``; each part keeps its last row until the next."""

    def __init__(self, trace: HumanTrace, options: SensorOptions | None = None) -> None:
        self.trace = trace
        self.options = options or SensorOptions()
        self.noise = self.options.noise
        # the parts' rows as arrays and as Python lists (bisect on floats is numpy's
        # searchsorted, and list items are cheaper to pick than numpy rows; np.array gives
        # back the same doubles), made once per trace (a sweep's runs share them)
        self._tracks, (_, self._rows) = _tables(trace)
        self._draws = 6 * len(self._rows)
        """Noise draws per sample: six per part of the trace (the present ones use theirs)."""
        self._cached: SensorReading | None = None
        self._valid_from = math.inf
        self._valid_until = -math.inf
        self.upcoming: SensorReading | None = None
        """The sample after the one held, made ahead (``None`` until it is made)."""
        self._ahead: list[Any] = []
        """The upcoming sample's work so far: [k, noise stage...] (see :meth:`_make_ahead`)."""

    def read(self, t: float) -> SensorReading:
        """The latest sample available at ``t`` (capture at k / rate, available after latency).

        While a sample is held, each read of it again does one step of making the next sample
        ahead (:attr:`upcoming`; :meth:`_make_ahead`): a reading depends only on its sample
        number, so making it early changes no number and spreads the work over the cycles of
        the hold.
        """
        if self._valid_from <= t < self._valid_until and self._cached is not None:
            cached = self._cached
            upcoming = self.upcoming
            if upcoming is None or upcoming.sample <= cached.sample:
                self._make_ahead(cached.sample + 1)
            return cached
        o = self.options
        k = math.floor((t - o.latency) * o.rate + 1e-9)
        if k < 0:
            return SensorReading(-1, 0.0, (), EMPTY, None)
        if self._cached is not None and self._cached.sample == k:
            return self._cached
        upcoming = self.upcoming
        reading = upcoming if upcoming is not None and upcoming.sample == k else self._reading(k)
        self._cached = reading
        self._valid_from = k / o.rate + o.latency - 1e-9 / o.rate
        self._valid_until = (k + 1) / o.rate + o.latency - 1e-9 / o.rate
        return reading

    def held(self) -> tuple[float, float]:
        """The times [s] from and until which :meth:`read` gives the reading it gave last."""
        if self._cached is None:
            return math.inf, -math.inf
        return self._valid_from, self._valid_until

    def _make_ahead(self, k: int) -> None:
        """One step of making sample ``k`` ahead, a few microseconds each.

        The noise generator of a sample is ``default_rng([seed, k])``, made in its three
        parts (seed sequence, bit generator, draws: the same numbers), then the reading.
        """
        work = self._ahead
        if not work or work[0] != k:
            work[:] = [k]
        o = self.options
        if o.noise > 0 and self._draws:
            stage = len(work)
            if stage == 1:
                work.append(np.random.SeedSequence([o.seed, k]))
                return
            if stage == 2:
                work.append(np.random.PCG64(work[1]))
                return
            if stage == 3:
                work.append(np.random.Generator(work[2]).uniform(-o.noise, o.noise, self._draws))
                return
            self.upcoming = self._reading(k, work[3])
        else:
            self.upcoming = self._reading(k)
        work.clear()

    def _reading(self, k: int, draws: Any = None) -> SensorReading:
        """Sample ``k`` (captured at k / rate) as the sensor gives it.

        ``draws`` are the sample's noise draws when made already (:meth:`_make_ahead`).
        """
        o = self.options
        stamp = k / o.rate
        names: list[str] = []
        starts, ends, radii = [], [], []
        fault = None
        for name, times, s, e, r in self._rows:
            i = bisect.bisect_right(times, stamp + 1e-9) - 1
            if i < 0 or r[i] <= 0:  # not yet there, or left (a radius-0 row): not a fault
                continue
            if o.stale_after is not None and stamp - times[i] > o.stale_after and fault is None:
                fault = f"part '{name}' not refreshed for {stamp - times[i]:.2f} s"
            names.append(name)
            starts.append(s[i])
            ends.append(e[i])
            radii.append(r[i])
        if not names:
            return SensorReading(k, stamp, (), EMPTY, fault)
        if o.noise > 0:
            # every sample has its own generator (seed, k), so a sample's noise never depends
            # on which samples were read before; one draw of 6 per part gives the same numbers
            # as one draw per part
            if draws is None:
                draws = np.random.default_rng([o.seed, k]).uniform(-o.noise, o.noise, self._draws)
            jitter = draws[: 6 * len(names)].reshape(-1, 6)
            start_array = np.array(starts) + jitter[:, :3]
            end_array = np.array(ends) + jitter[:, 3:]
        else:  # + 0.0 as the noise-free draw always did (a -0.0 end is sensed as 0.0)
            start_array, end_array = np.array(starts) + 0.0, np.array(ends) + 0.0
        capsules = CapsuleSet(start_array, end_array, np.array(radii))
        return SensorReading(k, stamp, tuple(names), capsules, fault)
