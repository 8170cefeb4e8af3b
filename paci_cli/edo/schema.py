"""rosbridge-like checks of edo_core_msgs frames (ROS 1 rosbridge's behaviour, FACTS §4, §7).

A message with a field its type lacks, or a value of the wrong type, is refused whole; a missing
field takes its default.
"""

from __future__ import annotations

from typing import Any

POSE = {k: float for k in ("x", "y", "z", "a", "e", "r")}
POINT: dict[str, Any] = {
    "data_type": int,
    "cartesian_data": {**POSE, "config_flags": str},
    "joints_mask": int,
    "joints_data": list,
}
MOVEMENT_COMMAND: dict[str, Any] = {
    "move_command": int,
    "move_type": int,
    "ovr": int,
    "delay": int,
    "remote_tool": int,
    "cartesian_linear_speed": float,
    "target": POINT,
    "via": POINT,
    "tool": POSE,
    "frame": POSE,
}
PAYLOAD = {k: float for k in ("mass", "x", "y", "z", "xx", "yy", "zz", "xy", "xz", "yz")}
SCHEMAS: dict[str, dict[str, Any]] = {
    "edo_core_msgs/JointInit": {"mode": int, "joints_mask": int, "reduction_factor": float},
    "edo_core_msgs/JointReset": {
        "joints_mask": int,
        "disengage_steps": int,
        "disengage_offset": float,
    },
    "edo_core_msgs/JointCalibration": {"joints_mask": int},
    "std_msgs/Bool": {"data": bool},
    "std_msgs/Int8": {"data": int},
}


def check_fields(message: Any, spec: dict[str, Any], path: str = "") -> list[str]:
    """Problems ROS 1 rosbridge would refuse: unknown fields and wrong types (missing is fine)."""
    if not isinstance(message, dict):
        return [f"{path or 'msg'}: not a message"]
    problems = [f"{path}{k}: no such field" for k in message if k not in spec]
    for key, kind in spec.items():
        if key not in message:
            continue
        value = message[key]
        if isinstance(kind, dict):
            problems += check_fields(value, kind, f"{path}{key}.")
        elif kind is float and (isinstance(value, bool) or not isinstance(value, (int, float))):
            problems.append(f"{path}{key}: not a number")
        elif kind is int and (isinstance(value, bool) or not isinstance(value, int)):
            problems.append(f"{path}{key}: not an integer")
        elif kind is bool and not isinstance(value, bool):
            problems.append(f"{path}{key}: not a bool")
        elif kind in (str, list) and not isinstance(value, kind):
            problems.append(f"{path}{key}: not a {kind.__name__}")
    return problems


def with_defaults(message: dict[str, Any], spec: dict[str, Any]) -> dict[str, Any]:
    """The message with every missing field at its default (zero, empty)."""
    out: dict[str, Any] = {}
    for key, kind in spec.items():
        if isinstance(kind, dict):
            out[key] = with_defaults(message.get(key) or {}, kind)
        else:
            out[key] = message.get(key, kind())
    return out
