"""The live rosbridge source against a fake tracker on 127.0.0.1 (a real WebSocket server).

The tracker replays the example bag at its recorded pace, stamped with the wall clock. The
fault rules are tested on :class:`LiveSensor` with a clock the test drives (no sleeps, no
timing thresholds); the runs check decisions and outcomes only.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from paci_cli.errors import UserError
from paci_cli.human.sources.fake_tracker import FakeTracker, bag_messages
from paci_cli.human.sources.mapping import load_mapping
from paci_cli.human.sources.rosbridge import LiveSensor, parse_url
from paci_cli.human.trace import load_trace
from tests.human.test_sources import MAP, SENSING, decisions, run

pytest.importorskip("websockets")


@pytest.fixture(scope="module")
def recording() -> tuple[str, str, list]:
    return bag_messages(SENSING / "operator.bag")


def _serve(recording, **scenario) -> tuple[FakeTracker, str]:
    topic, msgtype, messages = recording
    tracker = FakeTracker(topic, msgtype, messages, **scenario)
    port = tracker.start()
    return tracker, f"rosbridge://127.0.0.1:{port}{topic}"


def _run_live(url: str, out: Path, **options):
    from paci_cli.api import run_plan_files
    from paci_cli.human.sensor import SensorOptions
    from paci_cli.run.loop import RunOptions
    from tests.human.test_sources import sensing_plan

    return run_plan_files(
        sensing_plan(), url, out, RunOptions(**options), SensorOptions(), human_map=MAP
    )


@pytest.mark.timeout(180)
def test_a_live_stream_of_the_motion_gives_the_csv_decisions(recording, tmp_path):
    expected = decisions(run(SENSING / "operator.csv").summary)
    tracker, url = _serve(recording)
    try:
        result = _run_live(url, tmp_path / "live")
    finally:
        tracker.stop()
    assert result.status == "completed", result.summary.reason
    live = decisions(result.summary)
    # the same stops and switches; their times follow the wall clock
    assert [(i, stops, [s[1:] for s in sw]) for i, stops, sw in live] == [
        (i, stops, [s[1:] for s in sw]) for i, stops, sw in expected
    ]
    received = load_trace(tmp_path / "live" / "received.csv")
    assert received.people() == ["p0", "p1"]  # p1 left at 9.5 s: no sensor fault
    assert received.parts["p1/forearm"].radii[-1] == 0.0
    sensing = json.loads((tmp_path / "live" / "sensing.json").read_text(encoding="utf-8"))
    assert sensing["messages"] >= len(recording[2]) // 2 and sensing["problem"] is None
    events = [json.loads(line) for line in (tmp_path / "live" / "events.jsonl").open()]
    assert not [e for e in events if e["type"] == "sensor_fault"]


@pytest.mark.timeout(120)
def test_a_live_source_that_goes_silent_ends_in_fail_safe(recording, tmp_path):
    tracker, url = _serve(recording, silent_after=1.0)
    try:
        result = _run_live(url, tmp_path / "silent", max_time=60.0)
    finally:
        tracker.stop()
    assert tracker.silenced.is_set()
    assert result.status == "failsafe"
    assert result.summary.reason.startswith("sensor fault: source silent for ")
    assert result.exit_code == 4


@pytest.mark.timeout(120)
def test_everyone_leaving_a_live_scene_is_not_a_fault(recording, tmp_path):
    tracker, url = _serve(recording, drop={0: 0.5, 1: 0.0})
    try:
        result = _run_live(url, tmp_path / "empty", max_time=3.0)
    finally:
        tracker.stop()
    assert result.status == "timeout"  # ran on to --max-time: no fail-safe
    received = load_trace(tmp_path / "empty" / "received.csv")
    assert all(track.radii[-1] == 0.0 for track in received.parts.values())


def test_no_tracker_is_a_located_user_error(tmp_path):
    with pytest.raises(UserError, match=r"cannot connect to rosbridge://127\.0\.0\.1:9/body"):
        _run_live("rosbridge://127.0.0.1:9/body", tmp_path / "none")


@pytest.mark.parametrize("url", ["rosbridge://", "rosbridge://host:notaport/t", "rosbridge://h:1"])
def test_bad_urls_are_refused(url):
    with pytest.raises(UserError, match="is not rosbridge://HOST:PORT/TOPIC"):
        parse_url(url)


# -- the fault rules, on a clock the test drives ---------------------------------------------
class Clock:
    def __init__(self) -> None:
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now


def _markers(people: dict[int, float], stamp: float) -> dict:
    sec, nanosec = int(stamp), round((stamp % 1) * 1e9)
    return {
        "markers": [
            {
                "header": {"stamp": {"sec": sec, "nanosec": nanosec}},
                "id": person * 100 + joint,
                "action": 0,
                "pose": {"position": {"x": x, "y": 0.0, "z": 0.0}},
            }
            for person, x in people.items()
            for joint in (13, 14)
        ]
    }


@pytest.fixture
def live() -> tuple[LiveSensor, Clock]:
    clock = Clock()
    return LiveSensor(load_mapping(MAP), stale_after=0.5, clock=clock), clock


def test_silence_longer_than_the_limit_is_a_fault(live):
    sensor, clock = live
    sensor.receive(_markers({0: 0.5}, clock.now))
    clock.now += 0.5
    assert sensor.read(0.0).fault is None
    clock.now += 0.01
    assert sensor.read(0.0).fault == "source silent for 0.51 s (limit 0.5 s)"


def test_a_message_older_than_the_limit_is_a_fault(live):
    sensor, clock = live
    sensor.receive(_markers({0: 0.5}, clock.now - 0.75))
    assert sensor.read(0.0).fault == "message age 0.75 s above 0.5 s"


def test_a_tracked_part_not_refreshed_is_a_fault_and_a_person_leaving_is_not(live):
    sensor, clock = live
    sensor.receive(_markers({0: 0.5, 1: 0.8}, clock.now))
    assert sensor.read(0.0).names == ("p0/forearm", "p1/forearm")
    for _ in range(3):  # p1 leaves (no longer published); p0 stays
        clock.now += 0.3
        sensor.receive(_markers({0: 0.5}, clock.now))
    reading = sensor.read(0.0)
    assert reading.names == ("p0/forearm",) and reading.fault is None
    for _ in range(2):  # p0 is still published, but its wrist is lost: the forearm ages
        clock.now += 0.3
        sensor.receive(_elbow(clock.now))
    assert sensor.read(0.0).fault == "part 'p0/forearm' not refreshed for 0.60 s"


def _elbow(stamp: float) -> dict:
    message = _markers({0: 0.5}, stamp)
    message["markers"] = message["markers"][:1]
    return message


def test_a_lost_connection_and_a_bad_message_are_faults(live):
    sensor, clock = live
    sensor.receive(_markers({0: 0.5}, clock.now))
    sensor.receive({"markers": [{"id": 13, "action": 0}]})
    assert sensor.read(0.0).fault == "message 2: no field 'header'"
    sensor.closed()
    assert sensor.read(0.0).fault == "message 2: no field 'header'"
    fresh = LiveSensor(load_mapping(MAP), 0.5, clock=clock)
    fresh.receive(_markers({0: 0.5}, clock.now))
    fresh.closed()
    assert fresh.read(0.0).fault == "the rosbridge connection closed"
