"""telemetry.csv and sensed.csv are the same bytes whether rows are written one by one or in bulk.

The recorder buffers rows as numbers and formats them when it flushes; the file format
(docs/online.md, DESIGN §5) is what users parse, so it is checked against the format
written out here column by column.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.kin.collision import CapsuleSet
from paci_cli.run.recorder import RunRecorder, cost_columns

JOINTS = ["j1", "j2", "j3"]


def _row(t, segment, controller, costs, separation, progress, rate, q):
    columns = cost_columns()
    cells = [f"{t:.3f}", segment, controller]
    cells += [f"{costs[c]:.6g}" if c in costs else "" for c in columns]
    cells.append("" if math.isinf(separation) else f"{separation:.5f}")
    cells += [f"{progress:.4f}", f"{rate:.4f}", *(f"{v:.9f}" for v in q)]
    return ",".join(cells) + "\n"


cost = st.floats(-1e6, 1e6, allow_nan=False)
row = st.tuples(
    st.floats(0, 1e4),
    st.sampled_from(["a", "transfer-A-C"]),
    st.sampled_from(["stop_and_go", "replan", "fail_safe"]),
    st.dictionaries(st.sampled_from(cost_columns()), cost, max_size=4),
    st.one_of(st.just(math.inf), st.floats(-1.0, 10.0)),
    st.floats(0, 1),
    st.floats(0, 1),
    st.lists(st.floats(-7.0, 7.0), min_size=3, max_size=3),
)


@settings(max_examples=40, deadline=None)
@given(rows=st.lists(row, max_size=40), flush_every=st.integers(1, 7), repeat=st.booleans())
def test_bulk_formatting_gives_the_documented_rows(tmp_path_factory, rows, flush_every, repeat):
    out = tmp_path_factory.mktemp("rec") / "run"
    recorder = RunRecorder(out, JOINTS, flush_every=flush_every)
    expected = []
    for k, (t, segment, controller, costs, separation, progress, rate, q) in enumerate(rows):
        if repeat and k % 2:  # a robot at rest repeats its joints
            q = rows[k - 1][7]
        recorder.cycle(t, segment, controller, costs, separation, progress, rate, np.array(q))
        expected.append(_row(t, segment, controller, costs, separation, progress, rate, q))
    recorder.finish({"status": "completed"})
    lines = (out / "telemetry.csv").read_text().splitlines(keepends=True)
    assert lines[1:] == expected


def test_samples_are_written_as_sensed(tmp_path):
    recorder = RunRecorder(tmp_path / "run", JOINTS, flush_every=2)
    capsules = CapsuleSet(
        np.array([[0.1, -0.0, 0.123456], [1.0, 2.0, 3.0]]),
        np.array([[0.2, 0.3, 0.4], [1.5, 2.5, 3.5]]),
        np.array([0.045, 0.18]),
    )
    recorder.sample(0.2, ("forearm", "torso"), capsules)
    recorder.sample(0.4, (), CapsuleSet(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0)))
    recorder.finish({"status": "completed"})
    assert (tmp_path / "run" / "sensed.csv").read_text().splitlines() == [
        "time,part,x1,y1,z1,x2,y2,z2,radius",
        "0.200,forearm,0.1000,-0.0000,0.1235,0.2000,0.3000,0.4000,0.0450",
        "0.200,torso,1.0000,2.0000,3.0000,1.5000,2.5000,3.5000,0.1800",
    ]
