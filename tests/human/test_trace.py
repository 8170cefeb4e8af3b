"""Trace files: every malformed input gives a located error; the sensor samples like a sensor."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from paci_cli.cli.app import app
from paci_cli.human.sensor import EmulatedSensor, SensorOptions
from paci_cli.human.trace import TraceFileError, load_trace
from tests.conftest import write

HEADER = "time,part,x1,y1,z1,x2,y2,z2,radius,event\n"
GOOD = HEADER + (
    "0.0,forearm,0.45,-0.30,0.12,0.45,0.00,0.12,0.045,\n"
    "0.0,torso,0.80,0.00,0.00,0.80,0.00,0.60,0.18,\n"
    "1.0,forearm,0.50,-0.30,0.12,0.50,0.00,0.12,0.045,\n"
    "6.2,,,,,,,,,confirm\n"
)


def test_a_good_trace_loads_parts_and_events(tmp_path):
    trace = load_trace(write(tmp_path, "t.csv", GOOD))
    assert list(trace.parts) == ["forearm", "torso"]
    assert trace.confirms() == [6.2] and trace.estops() == []
    assert trace.duration == 6.2


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        ("time,part\n", "t.csv:1:1: error[trace-header]: the header must be:"),
        (
            HEADER + "0.0,forearm,0.4,0,0,0.4,0,0\n",
            "t.csv:2:1: error[trace-row]: expected 10 fields, found 8",
        ),
        (
            HEADER + "0.0,forearm,0.4,nan,0,0.4,0,0,0.04,\n",
            "t.csv:2:4: error[trace-value]: y1: nan is not finite",
        ),
        (
            HEADER + "0.0,forearm,0.4,0,0,0.4,0,0,inf,\n",
            "t.csv:2:9: error[trace-value]: radius: inf is not finite",
        ),
        (
            HEADER + "0.0,forearm,0.4,0,0,0.4,0,0,0,\n",
            "t.csv:2:9: error[trace-value]: radius 0 m must be > 0",
        ),
        (
            HEADER + "1.0,forearm,0.4,0,0,0.4,0,0,0.04,\n0.5,forearm,0.4,0,0,0.4,0,0,0.04,\n",
            "t.csv:3:1: error[trace-order]: time 0.5 s goes back",
        ),
        (
            HEADER + "1.0,,,,,,,,,confrim\n",
            "t.csv:2:10: error[trace-event]: unknown event 'confrim'",
        ),
        (
            HEADER + "1.0,hand,0.4,0,0,0.4,0,0,0.04,confirm\n",
            "t.csv:2:2: error[trace-row]: an event row carries no part or geometry",
        ),
        (
            HEADER + "x,forearm,0.4,0,0,0.4,0,0,0.04,\n",
            "t.csv:2:1: error[trace-value]: time: 'x' is not a number",
        ),
        ("", "t.csv:1:1: error[trace-header]: the file is empty"),
        (
            HEADER + "0.0,torso,0.8,0,0,0.8,0,0.6,0.18,\n1.0,head,0.8,0,0.9,0.8,0,0.9,0.1,\n",
            "t.csv:3:2: error[trace-part]: part 'head' first appears at 1 s",
        ),
    ],
)
def test_malformed_traces_give_located_errors(tmp_path, monkeypatch, body, expected):
    monkeypatch.chdir(tmp_path)
    write(tmp_path, "t.csv", body)
    with pytest.raises(TraceFileError) as err:
        load_trace(tmp_path / "t.csv", "t.csv")
    assert err.value.diagnostics[0].format_text().startswith(expected)


def test_every_problem_of_a_trace_is_reported(tmp_path):
    body = HEADER + "0.0,a,0,0,0,0,0,0,-1,\n0.1,b,0,0,0,0,0,0,x,\n0.2,,,,,,,,,boom\n"
    with pytest.raises(TraceFileError) as err:
        load_trace(write(tmp_path, "t.csv", body))
    assert [d.line for d in err.value.diagnostics] == [2, 3, 4]


def test_the_sensor_holds_samples_between_its_instants(tmp_path):
    trace = load_trace(write(tmp_path, "t.csv", GOOD))
    sensor = EmulatedSensor(trace, SensorOptions(rate=5.0, noise=0.0))
    a, b, c = sensor.read(0.0), sensor.read(0.19), sensor.read(1.0)
    assert a.sample == b.sample == 0 and c.sample == 5
    assert np.allclose(a.capsules.starts[0], [0.45, -0.30, 0.12])
    assert np.allclose(c.capsules.starts[0], [0.50, -0.30, 0.12])


def test_latency_delays_and_noise_is_bounded_and_seeded(tmp_path):
    trace = load_trace(write(tmp_path, "t.csv", GOOD))
    late = EmulatedSensor(trace, SensorOptions(rate=5.0, noise=0.0, latency=0.3))
    assert late.read(0.2).sample == -1 and late.read(1.25).stamp == pytest.approx(0.8)
    noisy = [EmulatedSensor(trace, SensorOptions(noise=0.01, seed=s)).read(0.5) for s in (3, 3, 4)]
    assert np.array_equal(noisy[0].capsules.starts, noisy[1].capsules.starts)
    assert not np.array_equal(noisy[0].capsules.starts, noisy[2].capsules.starts)
    assert np.max(np.abs(noisy[0].capsules.starts[0] - [0.45, -0.30, 0.12])) <= 0.01


def test_a_part_that_stops_reporting_is_a_fault(tmp_path):
    trace = load_trace(write(tmp_path, "t.csv", GOOD))
    sensor = EmulatedSensor(trace, SensorOptions(noise=0.0, stale_after=0.5))
    assert sensor.read(0.4).fault is None
    assert "not refreshed" in (sensor.read(0.6).fault or "")


def test_run_refuses_a_bad_trace_with_exit_1(tmp_path):
    from paci_cli.api import compile_task
    from tests.conftest import CORPUS

    plan = tmp_path / "p.json"
    compile_task(CORPUS / "valid" / "minimal.yaml", plan)
    bad = write(tmp_path, "bad.csv", HEADER + "0.0,forearm,0.4,0,0,0.4,0,0,-1,\n")
    result = CliRunner().invoke(
        app, ["run", str(plan), "--human", str(bad), "--out", str(tmp_path / "r")]
    )
    assert result.exit_code == 1
    assert "bad.csv:2:9: error[trace-value]" in result.output
    assert not (tmp_path / "r" / "summary.json").exists()


def test_run_refuses_a_modified_plan_with_exit_1(tmp_path):
    import json

    from paci_cli.api import compile_task
    from tests.conftest import CORPUS

    plan = tmp_path / "p.json"
    compile_task(CORPUS / "valid" / "minimal.yaml", plan)
    data = json.loads(plan.read_text())
    data["segments"][0]["behavior"]["reaction_distance"] = 0.01
    plan.write_text(json.dumps(data))
    trace = write(tmp_path, "t.csv", GOOD)
    result = CliRunner().invoke(
        app, ["run", str(plan), "--human", str(trace), "--out", str(tmp_path / "r")]
    )
    assert result.exit_code == 1
    assert "modified after compiling" in result.output
