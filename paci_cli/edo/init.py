"""Bringing a freshly powered e.DO to CALIBRATED: a state machine over eDO_core's transitions.

eDO_core 3.2.0 (``InitState``, ``BrakeState``, ``NotCalibrateState``, ``StateManager``): a
joint init in INIT passes through COMMAND and NOT_CALIBRATED (one cycle) to BRAKED; a brake
release is accepted only in BRAKED and leads, through COMMAND, to NOT_CALIBRATED; a calibration
there leads, through COMMAND, back to NOT_CALIBRATED and, once no joint reports itself
uncalibrated, to CALIBRATED. Each step therefore waits for a machine state received *after* its
command and equal to the state the command leads to, never for a state that already held.
Calibration sets every joint's zero where it stands, so the operator first puts the joints on
their notches.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

from paci_cli.edo import protocol as p
from paci_cli.edo.client import EdoClient


class InitStep(NamedTuple):
    """One transition: the command, the state it is accepted in and the state it leads to."""

    name: str
    topic: str
    message: dict[str, Any]
    accepted_in: int
    leads_to: frozenset[int]


STEPS = (
    InitStep("joint init", p.T_INIT, p.joint_init(), p.INIT, frozenset({p.BRAKED})),
    # a robot whose joints kept their calibration leaves NOT_CALIBRATED within one cycle
    InitStep(
        "brake release",
        p.T_RESET,
        p.joint_reset(),
        p.BRAKED,
        frozenset({p.NOT_CALIBRATED, p.CALIBRATED}),
    ),
    InitStep(
        "calibration",
        p.T_CALIB,
        p.joint_calibration(),
        p.NOT_CALIBRATED,
        frozenset({p.CALIBRATED}),
    ),
)

NOTCHES = (
    "calibration sets every joint's zero where it stands: put each joint on its notch "
    "(arm straight up) before going on"
)


def initialise(
    client: EdoClient,
    before_calibrating: Callable[[str], None] | None = None,
    on_step: Callable[[str], None] | None = None,
) -> list[str]:
    """Walk the robot from its current state to CALIBRATED; return the steps taken.

    Args:
        client: a connected client (machine state received).
        before_calibrating: called with :data:`NOTCHES` before the calibration command; it
            returns when the operator has aligned the joints (or raises to abort).
        on_step: called with each step's name before its command is sent.

    Raises:
        EdoError: a state no step leads from (MACHINE_ERROR, BRAKES_CHECK, ...), or a step
            whose state did not come within ``options.init_timeout``.
    """
    done: list[str] = []
    timeout = client.options.init_timeout
    while True:
        client.wait_for(
            lambda: client.state is not None and client.state[0] != p.COMMAND,
            timeout,
            "the robot stayed busy (COMMAND)",
        )
        assert client.state is not None
        state = client.state[0]
        if state == p.CALIBRATED:
            return done
        step = next((s for s in STEPS if s.accepted_in == state), None)
        if step is None:
            hints = {
                p.MACHINE_ERROR: "MACHINE_ERROR needs a restart of the robot",
                p.MOVING: "wait for the move to end",
            }
            raise p.EdoError(
                f"cannot initialise from {p.state_name(state)}",
                hints.get(state, "bring the robot to INIT, BRAKED or NOT_CALIBRATED"),
            )
        if step.topic == p.T_CALIB and before_calibrating is not None:
            before_calibrating(NOTCHES)
        if on_step is not None:
            on_step(step.name)
        with client.lock:
            seen = client.state_count
        client.publish(step.topic, step.message)

        def arrived(step: InitStep = step, seen: int = seen) -> bool:
            if client.state is not None and client.state[0] == p.MACHINE_ERROR:
                return True
            return (
                client.state_count > seen
                and client.state is not None
                and client.state[0] in step.leads_to
            )

        try:
            client.wait_for(arrived, timeout, "")
        except p.EdoError:
            now = p.state_name(client.state[0] if client.state else None)
            raise p.EdoError(
                f"{step.name}: the robot did not reach "
                f"{' or '.join(p.state_name(s) for s in sorted(step.leads_to))} within "
                f"{timeout:g} s (it is {now})",
                "see the robot's tablet for the failing joint; power-cycle if a joint is absent",
            ) from None
        if client.state is not None and client.state[0] == p.MACHINE_ERROR:
            raise p.EdoError(f"{step.name}: the robot went to MACHINE_ERROR", "restart the robot")
        done.append(step.name)
