"""Write the sensing example (docs/sensing.md): one operator motion as ROS bags and a CSV trace.

The motion, in the robot base frame: operator p0 stands across the table and, 7 s in, reaches
across the e.DO's transfer from A to C with the right forearm, stays, and withdraws; operator
p1 walks up beside the table 2 s in and leaves the scene 9.5 s in (no longer published). A
body tracker (Azure Kinect style) publishes it at 10 Hz as visualization_msgs/MarkerArray on
/body_tracking_data, in its camera frame (examples/sensing/map.yaml gives the transform).

Writes examples/sensing/operator.bag (ROS 1), operator-ros2/ (ROS 2, sqlite3) and operator.csv
(the same, through the map, as ``paci trace import`` writes it); :func:`messages` gives the
recording to tests (an MCAP variant is written there, not committed).
Run: ``.venv/bin/python tools/make_sensing_example.py``. Deterministic: same files every time.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from paci_cli.human.sources.bagwriter import Storage, write_bag  # noqa: E402
from paci_cli.human.sources.mapping import SensingMap, load_mapping  # noqa: E402

FOLDER = ROOT / "examples" / "sensing"
TOPIC = "/body_tracking_data"
MSGTYPE = "visualization_msgs/msg/MarkerArray"
RATE = 10.0
"""Tracker rate [Hz]."""
DURATION = 18.0
"""Length of the recording [s]."""
EPOCH = 1_765_000_000.0
"""Tracker stamp of the first message [s] (a fixed date: the files never change)."""
LATENCY = 0.03
"""Capture to recording delay [s] (the bag's receive times)."""
JOINTS = {
    "pelvis": 0,
    "neck": 3,
    "shoulder_right": 12,
    "elbow_right": 13,
    "wrist_right": 14,
    "head": 26,
}
REACH = (7.0, 7.5, 15.0, 15.5)
"""p0's forearm: starts reaching, lies across the path, starts withdrawing, is back [s]."""
P1_SPAN = (2.0, 9.5)
"""p1 enters and leaves the scene [s]."""


def _smooth(t: float, a: float, b: float) -> float:
    s = min(1.0, max(0.0, (t - a) / (b - a)))
    return s * s * (3 - 2 * s)


def operator_p0(t: float) -> dict[str, np.ndarray]:
    """p0's joints at ``t`` [s] (base frame [m]): the forearm reaches across the path."""
    reach = _smooth(t, REACH[0], REACH[1]) - _smooth(t, REACH[2], REACH[3])
    wrist_x = 0.72 + (0.26 - 0.72) * reach
    elbow = np.array([wrist_x + 0.26, 0.0, 0.15])
    return {
        "pelvis": np.array([1.0, 0.0, 0.2]),
        "neck": np.array([1.0, 0.0, 0.7]),
        "head": np.array([1.0, 0.0, 0.95]),
        "shoulder_right": np.array([elbow[0] + 0.2, -0.12, 0.5]),
        "elbow_right": elbow,
        "wrist_right": np.array([wrist_x, 0.0, 0.15 - 0.005 * reach]),
    }


def operator_p1(t: float) -> dict[str, np.ndarray]:
    """p1's joints at ``t`` [s]: walks from (2.2, 1.0) to (1.2, 0.7), stands, walks back."""
    there = _smooth(t, P1_SPAN[0], P1_SPAN[0] + 2.0) - _smooth(t, P1_SPAN[1] - 1.5, P1_SPAN[1])
    x = 2.2 + (1.2 - 2.2) * there
    y = 1.0 + (0.7 - 1.0) * there
    return {
        "pelvis": np.array([x, y, 0.2]),
        "neck": np.array([x, y, 0.7]),
        "head": np.array([x, y, 0.95]),
        "shoulder_right": np.array([x, y - 0.18, 0.62]),
        "elbow_right": np.array([x, y - 0.2, 0.35]),
        "wrist_right": np.array([x - 0.05, y - 0.2, 0.12]),
    }


def _stamp(t: float) -> dict[str, int]:
    ns = round((EPOCH + t) * 1e9)
    return {"sec": ns // 1_000_000_000, "nanosec": ns % 1_000_000_000}


def messages(mapping: SensingMap) -> list[tuple[int, dict[str, Any]]]:
    """(receive time [ns], MarkerArray) of the whole recording."""
    out = []
    for k in range(int(DURATION * RATE) + 1):
        t = k / RATE
        people = [(0, operator_p0(t))]
        if P1_SPAN[0] <= t < P1_SPAN[1]:
            people.append((1, operator_p1(t)))
        markers = []
        for person, joints in people:
            for name, index in JOINTS.items():
                # base frame -> the camera's frame (the inverse of the map's transform)
                local = mapping.rotation.T @ (joints[name] - mapping.translation)
                x, y, z = (round(float(c), 6) for c in local)
                markers.append(
                    {
                        "header": {"stamp": _stamp(t), "frame_id": "depth_camera_link"},
                        "id": person * 100 + index,
                        "type": 2,
                        "action": 0,
                        "pose": {"position": {"x": x, "y": y, "z": z}, "orientation": {"w": 1.0}},
                        "scale": {"x": 0.05, "y": 0.05, "z": 0.05},
                        "color": {"r": 0.2, "g": 0.8, "b": 0.2, "a": 1.0},
                        "lifetime": {"sec": 0, "nanosec": 250_000_000},
                    }
                )
        out.append((round((EPOCH + t + LATENCY) * 1e9), {"markers": markers}))
    return out


def main() -> None:
    """Write the three bags and the CSV."""
    from paci_cli.human.sources.rosbag import read_bag
    from paci_cli.human.trace import trace_rows, write_trace

    mapping = load_mapping(FOLDER / "map.yaml")
    recording = messages(mapping)
    targets: list[tuple[Storage, Path]] = [
        ("ros1", FOLDER / "operator.bag"),
        ("db3", FOLDER / "operator-ros2"),
    ]
    for storage, target in targets:
        if target.is_dir():
            shutil.rmtree(target)
        elif target.exists():
            target.unlink()
        write_bag(target, storage, TOPIC, MSGTYPE, recording)
        print(f"wrote {target.relative_to(ROOT)}")
    trace, info = read_bag(FOLDER / "operator.bag", mapping)
    rows = trace_rows(trace)
    write_trace(FOLDER / "operator.csv", rows)
    print(f"wrote examples/sensing/operator.csv: {len(rows)} rows from {info.messages} messages")


if __name__ == "__main__":
    main()
