"""edo_core_msgs on the wire: codes, states, message builders (FACTS §4–5, eDO_core 3.2.0).

Messages carry only the fields Comau's own client (pyedo 0.7) sends: rosbridge fills omitted
fields with defaults, but rejects a whole message with a field the robot's edo_core_msgs do
not have (``payload`` exists only from 3.1.2), so the narrowest common set is the safe one.
"""

from __future__ import annotations

import math
from typing import Any

from paci_cli.errors import BackendError, Diagnostic

# move_command, move_type / data_type, delay (FACTS §5)
MOVE, CANCEL, PAUSE, RESUME, JOG, JOG_STOP = 77, 67, 80, 82, 74, 83
JOINT = 74
FLY, STOP_AT_TARGET, JOG_DELAY = 255, 0, 255
MASK_ARM, MASK_GRIPPER, MASK_ALL = 63, 64, 127

# MachineState.current_state
INIT, NOT_CALIBRATED, CALIBRATED, MOVING, JOGGING = 0, 1, 2, 3, 4
MACHINE_ERROR, BRAKED, BRAKES_CHECK, MOVE_TEST, COMMAND = 5, 6, 7, 8, 255
STATE_NAMES = {
    INIT: "INIT",
    NOT_CALIBRATED: "NOT_CALIBRATED",
    CALIBRATED: "CALIBRATED",
    MOVING: "MOVE",
    JOGGING: "JOG",
    MACHINE_ERROR: "MACHINE_ERROR",
    BRAKED: "BRAKED",
    BRAKES_CHECK: "BRAKES_CHECK",
    MOVE_TEST: "MOVE_TEST",
    COMMAND: "COMMAND",
}

# MachineState.opcode bits
BRAKE_ACTIVE, EMERGENCY_STOP, FENCE, JOINT_UNCALIBRATED = 64, 128, 256, 8
HARD_STOP_BITS = BRAKE_ACTIVE | EMERGENCY_STOP | FENCE

# MovementFeedback.type
RECEIVED, NEED_DATA, EXECUTED, FAILED, REJECTED, BUFFER_FULL = 0, 1, 2, -1, -2, -3
#: ``data`` of a type-2 ack that completes a move: finished (10, 11) or finished after a dwell.
MOVE_DONE = frozenset({10, 11, 13})
DROPPED_BY_CANCEL, PAUSE_DONE, RESUME_DONE, CANCEL_DONE, DROPPED_BUFFER_FULL = 20, 40, 50, 60, 100
ORL_ERRORS = {
    -51: "joint out of range",
    -52: "Cartesian target out of the work range",
    -59: "singular position",
    -101: "unknown move type",
    -102: "ORL not initialised",
    -103: "move failed",
    -104: "generic error",
}

# topics and types (ROS 1 names, as the robot's rosbridge expects them)
T_MOVE, T_JOG = "/bridge_move", "/bridge_jog"
T_INIT, T_RESET, T_CALIB = "/bridge_init", "/bridge_jnt_reset", "/bridge_jnt_calib"
T_STATE, T_ACK, T_JOINTS = "/machine_state", "/machine_movement_ack", "/usb_jnt_state"
T_HB_START, T_HB = "/tablet_HB_start", "/tablet_HB"
MOVE_TYPE = "edo_core_msgs/MovementCommand"
TYPES = {
    T_MOVE: MOVE_TYPE,
    T_JOG: MOVE_TYPE,
    T_INIT: "edo_core_msgs/JointInit",
    T_RESET: "edo_core_msgs/JointReset",
    T_CALIB: "edo_core_msgs/JointCalibration",
    T_STATE: "edo_core_msgs/MachineState",
    T_ACK: "edo_core_msgs/MovementFeedback",
    T_JOINTS: "edo_core_msgs/JointStateArray",
    T_HB_START: "std_msgs/Bool",
    T_HB: "std_msgs/Int8",
}


class EdoError(BackendError):
    """The robot refused, failed or did not answer; the stream stops."""

    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message, [Diagnostic("e.DO", 0, 0, "edo", message, hint)])


def state_name(state: int | None) -> str:
    """The name of a machine state (``unknown`` before the first one)."""
    return "unknown" if state is None else STATE_NAMES.get(state, str(state))


def _pose() -> dict[str, float]:
    return {"x": 0.0, "y": 0.0, "z": 0.0, "a": 0.0, "e": 0.0, "r": 0.0}


def _point(data_type: int, mask: int, data: list[float]) -> dict[str, Any]:
    return {
        "data_type": data_type,
        "cartesian_data": {**_pose(), "config_flags": ""},
        "joints_mask": mask,
        "joints_data": data,
    }


def movement_command(
    command: int = MOVE,
    joints_deg: list[float] | None = None,
    mask: int = MASK_ARM,
    delay: int = STOP_AT_TARGET,
    speed: int = 100,
) -> dict[str, Any]:
    """An edo_core_msgs/MovementCommand with exactly pyedo 0.7's fields.

    Args:
        command: ``MOVE``, ``CANCEL``, ``PAUSE``, ``RESUME``, ``JOG`` or ``JOG_STOP``.
        joints_deg: joint targets [deg] (the gripper, index 6, in [mm]).
        mask: bit i = joint i + 1.
        delay: ``FLY`` (blend), ``STOP_AT_TARGET`` or a dwell [s].
        speed: the override [%] (1–100; 0 would keep the previous one).
    """
    moving = command in (MOVE, JOG)
    return {
        "move_command": command,
        "move_type": JOINT if moving else 0,
        "ovr": speed if moving else 0,
        "delay": delay,
        "remote_tool": 0,
        "cartesian_linear_speed": 0.0,
        "target": _point(
            JOINT if moving else 0, mask if moving else 0, [float(v) for v in (joints_deg or [])]
        ),
        "via": _point(0, 0, []),
        "tool": _pose(),
        "frame": _pose(),
    }


def joint_init(mask: int = MASK_ALL) -> dict[str, Any]:
    """JointInit: discover the joints of ``mask`` (pyedo ``init7Axes``)."""
    return {"mode": 0, "joints_mask": mask, "reduction_factor": 0.0}


def joint_reset(mask: int = MASK_ALL) -> dict[str, Any]:
    """JointReset: the standard brake disengage (pyedo: 2000 steps, offset 3.5)."""
    return {"joints_mask": mask, "disengage_steps": 2000, "disengage_offset": 3.5}


def joint_calibration(mask: int = MASK_ALL) -> dict[str, Any]:
    """JointCalibration: the joints of ``mask`` are on their notches (q = 0)."""
    return {"joints_mask": mask}


def degrees(q: list[float]) -> list[float]:
    """Joint values [rad] → the robot's degrees, rounded to 1e-4 deg."""
    return [round(math.degrees(v), 4) for v in q]
