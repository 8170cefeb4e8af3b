"""The emulated sensor's noise: one generator per sample (seed, k), whatever the read order.

The noise of the next sample is made ahead, step by step, while one is held; what users rely on is that a sample's noise
is that of its own generator, so a run's results never depend on how (or how often) the sensor
was read before.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.human.sensor import EmulatedSensor, SensorOptions
from paci_cli.human.trace import trace_from_rows


def _trace():
    rows = [
        (0.0, "torso", (1.0, 0.0, 0.2, 1.0, 0.0, 0.7), 0.18, ""),
        (0.0, "forearm", (0.72, 0.0, 0.15, 0.98, 0.0, 0.15), 0.045, ""),
        (3.0, "hand", (0.5, -0.1, 0.1, 0.5, -0.1, 0.1), 0.05, ""),
        (5.0, "forearm", (0.6, -0.0, 0.15, 0.9, -0.0, -0.0), 0.045, ""),
    ]
    return trace_from_rows(rows)


def _expected(trace, options, k):
    """The reading of sample ``k`` by definition: parts in order, 6 draws of (seed, k) each."""
    stamp = k / options.rate
    rng = np.random.default_rng([options.seed, k])
    starts, ends = [], []
    for track in trace.parts.values():
        times, s, e, _ = track.arrays()
        i = int(np.searchsorted(times, stamp + 1e-9, side="right")) - 1
        if i < 0:
            continue
        jitter = rng.uniform(-options.noise, options.noise, 6)
        starts.append(s[i] + jitter[:3])
        ends.append(e[i] + jitter[3:])
    return np.array(starts), np.array(ends)


@settings(max_examples=30, deadline=None)
@given(
    seed=st.integers(0, 2**31),
    noise=st.sampled_from([0.0, 0.003, 0.01, 0.05]),
    ks=st.lists(st.integers(0, 128), min_size=1, max_size=20),
)
def test_each_sample_has_its_own_noise_in_any_read_order(seed, noise, ks):
    trace = _trace()
    options = SensorOptions(rate=5.0, noise=noise, seed=seed)
    sensor = EmulatedSensor(trace, options)
    for k in ks:  # any order, repeats and jumps
        reading = sensor.read(k / options.rate + 0.01)
        assert reading.sample == k
        starts, ends = _expected(trace, options, k)
        assert np.array_equal(reading.capsules.starts, starts)
        assert np.array_equal(reading.capsules.ends, ends)
        assert len(reading.names) == len(starts)


def test_noise_free_ends_are_the_trace_rows():
    trace = _trace()
    sensor = EmulatedSensor(trace, SensorOptions(noise=0.0))
    reading = sensor.read(6.0)
    assert reading.names == ("torso", "forearm", "hand")
    assert reading.capsules.ends[1].tolist() == [0.9, 0.0, 0.0]
    assert not np.signbit(reading.capsules.ends[1]).any()  # sensed as 0.0, as written
