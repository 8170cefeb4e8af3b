"""Human sources: the example motion as CSV, ROS 1 and ROS 2 bags gives the same decisions;
maps, bags and multi-person traces are validated with located errors."""

from __future__ import annotations

import functools
import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from paci_cli.cli.app import app
from paci_cli.errors import UserError
from paci_cli.human.sensor import EmulatedSensor, SensorOptions
from paci_cli.human.sources import open_source, source_kind
from paci_cli.human.sources.bagwriter import write_bag
from paci_cli.human.sources.mapping import MappingFileError, load_mapping
from paci_cli.human.sources.messages import MessageError, parse_pose_array, parse_tf
from paci_cli.human.sources.rosbag import BagFileError, read_bag
from paci_cli.human.trace import TraceFileError, load_trace
from tests.conftest import EXAMPLES, write

SENSING = EXAMPLES / "sensing"
MAP = SENSING / "map.yaml"
runner = CliRunner()


@functools.cache
def sensing_plan() -> Path:
    """The sensing example compiled once per test process (read it, never change it)."""
    import tempfile

    from paci_cli.api import compile_task

    out = Path(tempfile.mkdtemp()) / "sensing.plan.json"
    compile_task(SENSING / "task.yaml", out)
    return out


def decisions(summary) -> list[tuple[str, int, list[tuple[float, str, str]]]]:
    """Per segment: id, stops, switches (time, from, to)."""
    return [
        (s.id, s.stops, [(w.time, w.from_, w.to) for w in s.switches]) for s in summary.segments
    ]


def run(human: str | Path | None, human_map: Path | None = None, **options):
    from paci_cli.api import run_plan_files
    from paci_cli.run.loop import RunOptions

    return run_plan_files(
        sensing_plan(), human, None, RunOptions(**options), SensorOptions(), human_map=human_map
    )


def _mcap(tmp_path: Path) -> Path:
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "make_sensing_example", EXAMPLES.parent / "tools" / "make_sensing_example.py"
    )
    assert spec is not None and spec.loader is not None
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    target = tmp_path / "operator-mcap"
    write_bag(target, "mcap", tool.TOPIC, tool.MSGTYPE, tool.messages(load_mapping(MAP)))
    return target


def test_the_same_motion_as_csv_ros1_ros2_and_mcap_gives_the_same_decisions(tmp_path):
    csv = run(SENSING / "operator.csv")
    expected = decisions(csv.summary)
    transfer = expected[1]
    assert transfer[1] >= 1 and [s[1:] for s in transfer[2]] == [("stop_and_go", "reconnect")]
    for source in (SENSING / "operator.bag", SENSING / "operator-ros2", _mcap(tmp_path)):
        result = run(source, MAP)
        assert decisions(result.summary) == expected, source
        assert result.summary.total_time == csv.summary.total_time


def test_trace_import_writes_the_committed_csv_and_the_tool_the_committed_bag(tmp_path):
    out = tmp_path / "t.csv"
    args = ["trace", "import", str(SENSING / "operator-ros2"), "--map", str(MAP), "-o", str(out)]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    assert out.read_bytes() == (SENSING / "operator.csv").read_bytes()
    again = load_trace(out)
    assert again.people() == ["p0", "p1"]


def test_trace_show_summarises_people_parts_rate_and_departures():
    result = runner.invoke(
        app, ["trace", "show", str(SENSING / "operator.bag"), "--map", str(MAP), "--json"]
    )
    assert result.exit_code == 0, result.output
    shown = json.loads(result.output)
    assert [p["name"] for p in shown["people"]] == ["p0", "p1"]
    p1 = shown["people"][1]
    assert p1["parts"] == ["torso", "head", "upper_arm", "forearm"]
    assert (p1["first"], p1["last"], p1["leaves"]) == (2.0, 9.5, 1)
    assert shown["rate"] == 10.0 and shown["gaps"] == []
    assert shown["details"]["messages"] == 181


def test_the_old_trace_synthesis_command_still_works(tmp_path):
    out = tmp_path / "s.csv"
    result = runner.invoke(app, ["trace", str(sensing_plan()), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert list(load_trace(out).parts) == ["torso", "forearm"]


def test_sources_are_claimed_by_kind():
    assert source_kind("a/b.csv") == "csv"
    assert source_kind(str(SENSING / "operator.bag")) == "rosbag"
    assert source_kind(str(SENSING / "operator-ros2")) == "rosbag"
    assert source_kind("rosbridge://127.0.0.1:9090/body") == "rosbridge"


def test_a_bag_without_a_map_and_a_trace_with_one_are_refused():
    with pytest.raises(UserError, match="needs --map"):
        open_source(str(SENSING / "operator.bag"))
    with pytest.raises(UserError, match="--map is for tracker sources"):
        open_source(str(SENSING / "operator.csv"), MAP)


# -- the map -------------------------------------------------------------------------------
MAP_TEXT = MAP.read_text(encoding="utf-8")


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        (
            "markers: {person_stride: 100}",
            "markers: {person_strid: 100}",
            "m.yaml:12:11: error[unknown-field]: unknown field 'person_strid' in markers",
        ),
        (
            "radius: 0.18}",
            "radius: -0.18}",
            "m.yaml:21:51: error[value]: parts[0].radius = -0.18 must be > 0",
        ),
        (
            "version: 1",
            "version: 2",
            "m.yaml:8:10: error[unsupported-version]: sensing map version 2 is not supported",
        ),
        (
            "  - {name: head, from: head, radius: 0.12}",
            "  - {name: torso, from: head, radius: 0.12}",
            "m.yaml:21:3: error[value]: parts: parts named twice: ['torso']",
        ),
        (
            "message: marker_array",
            "message: markers",
            "m.yaml:9:10: error[value]: message: 'markers' is not one of marker_array, pose_array",
        ),
        ("topic: /body_tracking_data", "topic: /a\ntopic: /b", "error[duplicate-key]"),
    ],
)
def test_map_problems_are_located(tmp_path, old, new, expected):
    assert old in MAP_TEXT
    path = write(tmp_path, "m.yaml", MAP_TEXT.replace(old, new))
    with pytest.raises(MappingFileError) as caught:
        load_mapping(path, "m.yaml")
    shown = "\n".join(d.format_text() for d in caught.value.diagnostics)
    assert expected in shown, shown


def test_a_frame_pattern_needs_a_joint_group(tmp_path):
    path = write(tmp_path, "m.yaml", MAP_TEXT + 'frames: {pattern: "(?P<person>.+)"}\n')
    with pytest.raises(MappingFileError, match="invalid sensing map") as caught:
        load_mapping(path, "m.yaml")
    assert "needs a (?P<joint>...) group" in caught.value.diagnostics[0].message


# -- bags ----------------------------------------------------------------------------------
def _marker(ident: int, x: float, t: float = 0.0) -> dict:
    return {
        "header": {"stamp": {"sec": 100 + int(t), "nanosec": round((t % 1) * 1e9)}},
        "id": ident,
        "action": 0,
        "pose": {"position": {"x": x, "y": 0.0, "z": 0.0}},
    }


def _bag(tmp_path: Path, messages: list[dict], storage="ros1") -> Path:
    target = tmp_path / ("b.bag" if storage == "ros1" else "b2")
    stamped = [(int((100 + k * 0.1) * 1e9), m) for k, m in enumerate(messages)]
    write_bag(target, storage, "/body_tracking_data", "visualization_msgs/msg/MarkerArray", stamped)
    return target


def _arm(person: int, x: float, t: float) -> dict:
    return {"markers": [_marker(person * 100 + 13, x, t), _marker(person * 100 + 14, x + 0.2, t)]}


def test_a_bad_message_is_located_by_its_index(tmp_path):
    messages = [_arm(0, 0.5, 0.1 * k) for k in range(5)]
    messages[3]["markers"][0]["pose"]["position"]["x"] = math.nan
    bag = _bag(tmp_path, messages)
    with pytest.raises(BagFileError) as caught:
        read_bag(bag, load_mapping(MAP), "b.bag")
    text = caught.value.diagnostics[0].format_text()
    assert text.startswith("b.bag:4:0: error[bag]: message 4 on /body_tracking_data:"), text
    assert "is not finite" in text


def test_a_part_beyond_reach_is_refused(tmp_path):
    bag = _bag(tmp_path, [_arm(0, 50.0, 0.0)])
    with pytest.raises(BagFileError, match="beyond 20 m"):
        read_bag(bag, load_mapping(MAP), "b.bag")


def test_a_bag_with_too_many_messages_is_refused(tmp_path, monkeypatch):
    from paci_cli.human.sources import rosbag

    bag = _bag(tmp_path, [_arm(0, 0.5, 0.1 * k) for k in range(4)])
    monkeypatch.setattr(rosbag, "MAX_MESSAGES", 3)
    with pytest.raises(BagFileError, match="4 messages on the topic; paci reads at most 3"):
        read_bag(bag, load_mapping(MAP), "b.bag")


def test_garbage_and_missing_bags_and_topics_are_user_errors(tmp_path):
    garbage = tmp_path / "g.bag"
    garbage.write_bytes(b"#ROSBAG V2.0\n" + bytes(range(256)) * 4)
    with pytest.raises(BagFileError, match="not a readable ROS bag"):
        read_bag(garbage, load_mapping(MAP))
    with pytest.raises(BagFileError, match="no such bag"):
        read_bag(tmp_path / "none.bag", load_mapping(MAP))
    other = write(tmp_path, "o.yaml", MAP_TEXT.replace("/body_tracking_data", "/other"))
    with pytest.raises(BagFileError, match="no topic '/other' in the bag"):
        read_bag(SENSING / "operator.bag", load_mapping(other))


def test_people_who_stop_being_published_leave_and_come_back(tmp_path):
    messages = [
        _arm(0, 0.5, 0.0),
        {"markers": [_marker(13, 0.6, 0.1), *_arm(1, 0.7, 0.1)["markers"]]},  # p0: no wrist
        _arm(1, 0.7, 0.2),  # p0 is not published: gone
        _arm(0, 0.4, 0.3),  # p0 is back, p1 gone
        {"markers": [{"action": 3}]},  # DELETEALL: everyone leaves
    ]
    trace, _ = read_bag(_bag(tmp_path, messages, "db3"), load_mapping(MAP))
    p0 = trace.parts["p0/forearm"]
    assert (p0.times, p0.radii) == ([0.0, 0.2, 0.3, 0.4], [0.045, 0.0, 0.045, 0.0])
    p1 = trace.parts["p1/forearm"]
    assert (p1.times, p1.radii) == ([0.1, 0.2, 0.3], [0.045, 0.045, 0.0])


# -- several people in a CSV trace ---------------------------------------------------------
HEADER = "time,part,x1,y1,z1,x2,y2,z2,radius,event\n"
PEOPLE = HEADER + (
    "0.0,p0/forearm,0.45,-0.30,0.12,0.45,0.00,0.12,0.045,\n"
    "1.0,p1/forearm,0.80,0.30,0.12,0.80,0.50,0.12,0.045,\n"
    "2.0,p0/forearm,0.46,-0.30,0.12,0.46,0.00,0.12,0.045,\n"
    "3.0,p1,,,,,,,,leave\n"
    "4.0,p0/forearm,0.47,-0.30,0.12,0.47,0.00,0.12,0.045,\n"
)


def test_people_may_arrive_late_and_leave_without_a_sensor_fault(tmp_path):
    trace = load_trace(write(tmp_path, "t.csv", PEOPLE))
    assert trace.people() == ["p0", "p1"]
    sensor = EmulatedSensor(trace, SensorOptions(rate=10, noise=0, stale_after=2.5))
    assert sensor.read(0.5).names == ("p0/forearm",)
    assert sensor.read(1.5).names == ("p0/forearm", "p1/forearm")
    after = sensor.read(3.5)
    assert after.names == ("p0/forearm",) and after.fault is None
    stale = EmulatedSensor(trace, SensorOptions(rate=10, noise=0, stale_after=1.5)).read(2.9)
    assert stale.fault == "part 'p1/forearm' not refreshed for 1.90 s"


@pytest.mark.parametrize(
    ("row", "expected"),
    [
        ("1.0,forearm,0.4,0,0,0.4,0,0,0.04,\n", "t.csv:3:2: error[trace-part]: part 'forearm'"),
        ("1.0,p9,,,,,,,,leave\n", "t.csv:3:2: error[trace-part]: 'p9' leaves but no such"),
        ("1.0,,,,,,,,,leave\n", "t.csv:3:2: error[trace-row]: a leave row names a person"),
    ],
)
def test_multi_person_rows_are_checked(tmp_path, row, expected):
    text = HEADER + "0.0,p0/forearm,0.45,-0.30,0.12,0.45,0.00,0.12,0.045,\n" + row
    with pytest.raises(TraceFileError) as caught:
        load_trace(write(tmp_path, "t.csv", text), "t.csv")
    assert expected in caught.value.diagnostics[0].format_text()


# -- other message types -------------------------------------------------------------------
def test_pose_arrays_and_tf_messages_become_joints():
    mapping = load_mapping(MAP)
    stamp = {"sec": 5, "nanosec": 500_000_000}
    poses = {"header": {"stamp": stamp}, "poses": [{"position": {"x": 1, "y": 2, "z": 3}}]}
    frame = parse_pose_array(poses, mapping)
    assert frame.stamp == 5.5 and frame.people == {"p0": {"pelvis": (1.0, 2.0, 3.0)}}
    tf = {
        "transforms": [
            {
                "header": {"stamp": {"secs": 7, "nsecs": 0}},
                "child_frame_id": "alice/elbow",
                "transform": {"translation": {"x": 0.1, "y": 0.2, "z": 0.3}},
            },
            {"header": {"stamp": stamp}, "child_frame_id": "camera", "transform": {}},
        ]
    }
    frame = parse_tf(tf, mapping)
    assert frame.people == {"alice": {"elbow": (0.1, 0.2, 0.3)}} and not frame.complete
    with pytest.raises(MessageError, match="no field 'poses'"):
        parse_pose_array({"header": {"stamp": stamp}}, mapping)


# -- the nearest part of anyone ------------------------------------------------------------
point = st.floats(-1.0, 1.0, allow_nan=False)
capsule = st.tuples(point, point, st.floats(0.05, 0.9), point, point, st.floats(0.05, 0.9))


@given(people=st.lists(st.lists(capsule, min_size=1, max_size=3), min_size=1, max_size=4))
def test_the_distance_is_to_the_nearest_part_of_anyone(edo, people):
    from paci_cli.kin.collision import CapsuleSet, DistanceQuery

    query = DistanceQuery(edo)
    q = np.zeros(6)

    def distance(capsules):
        c = np.array(capsules, dtype=float)
        query.set_capsules(CapsuleSet(c[:, :3], c[:, 3:], np.full(len(c), 0.04)))
        return query.distance(q)

    everyone = distance([c for person in people for c in person])
    assert everyone == pytest.approx(min(distance(person) for person in people), abs=1e-9)
