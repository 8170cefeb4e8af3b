"""Each controller on its own, against a scripted segment (the narrow SegmentServices)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from paci_cli.behaviors.base import SafetyDistances
from paci_cli.controllers import CONTROLLERS
from paci_cli.controllers.base import Situation
from paci_cli.controllers.stop_and_go import RESUME_DWELL, RESUME_HYSTERESIS
from paci_cli.kin.collision import CapsuleSet
from paci_cli.kin.retime import hold
from paci_cli.run.detours import Attempt, Problem
from paci_cli.run.replanning import Detour, OnlinePlanning, Work

DIST = SafetyDistances(reaction=0.15, inflation=0.10, emergency=0.03, alert=0.30)


def capsules(x: float) -> CapsuleSet:
    return CapsuleSet(np.array([[x, 0.0, 0.1]]), np.array([[x, 0.2, 0.1]]), np.array([0.04]))


class ScriptedSegment:
    """SegmentServices double: attempts succeed or fail as scripted, the human is where told."""

    def __init__(self, outcomes, latency=0.0, noise=0.0):
        self.distances = DIST
        self.noise_allowance = 0.005 + 2 * noise
        self.online_planning = OnlinePlanning()
        self.outcomes = list(outcomes)
        self.latency = latency
        self.human_x = 0.5
        self.start = np.zeros(6)
        self.events = []
        self.attempts = []
        self.adopted = []

    def emit(self, kind, t, **fields):
        self.events.append((kind, t, fields))

    def problem(self):
        return Problem(self.start.copy(), capsules(self.human_x))

    def attempt(self, t, distance, reconnect, trigger):
        ok = self.outcomes.pop(0)
        detour = (
            Detour(hold(self.start, 0.5, 0.01), DIST.inflation, Work(10, 5), math.inf)
            if ok
            else None
        )
        attempt = Attempt(
            "reconnect" if reconnect else "replan",
            trigger,
            t,
            detour,
            "" if ok else "no path",
            Work(10, 5 if ok else 0),
            self.latency,
            self.problem(),
        )
        self.attempts.append(attempt)
        return attempt

    def adopt(self, attempt, t):
        self.adopted.append((attempt, t))


def situation(t, d, stopped=True):
    return Situation(t, d, 0.0, stopped)


def make(kind, segment):
    controller = CONTROLLERS.get(kind)(segment)
    controller.initialise(0.0)
    return controller


# -- stop and go ---------------------------------------------------------------------------
def test_stop_and_go_stops_within_t_and_resumes_after_hysteresis_and_dwell():
    c = make("stop_and_go", ScriptedSegment([]))
    assert c.update(situation(0.0, 0.5)) == 1.0
    assert c.update(situation(0.1, DIST.reaction)) == 0.0 and c.blocked
    # clear, but within the hysteresis: held
    assert c.update(situation(0.2, DIST.reaction + RESUME_HYSTERESIS / 2)) == 0.0
    # beyond it: held for the dwell, then released
    t0 = 0.3
    assert c.update(situation(t0, DIST.reaction + 2 * RESUME_HYSTERESIS)) == 0.0
    assert c.update(situation(t0 + RESUME_DWELL / 2, 1.0)) == 0.0
    assert c.update(situation(t0 + RESUME_DWELL, 1.0)) == 1.0 and not c.blocked


def test_stop_and_go_restarts_its_dwell_when_the_human_comes_back():
    c = make("stop_and_go", ScriptedSegment([]))
    c.update(situation(0.0, 0.1))
    c.update(situation(0.1, 1.0))
    c.update(situation(0.15, 0.16))  # back within the hysteresis band
    assert c.update(situation(0.1 + RESUME_DWELL, 1.0)) == 0.0


# -- replan / reconnect --------------------------------------------------------------------
@pytest.mark.parametrize("kind", ["replan", "reconnect"])
def test_it_plans_only_at_rest_and_follows_a_found_detour(kind):
    seg = ScriptedSegment([True])
    c = make(kind, seg)
    assert c.update(situation(0.0, 0.1, stopped=False)) == 0.0 and not seg.attempts
    assert c.update(situation(0.1, 0.1)) == 1.0
    assert len(seg.attempts) == 1 and seg.attempts[0].kind == kind
    assert seg.attempts[0].trigger == "first attempt"
    assert c.committed and not c.blocked


def test_the_robot_stays_stopped_for_the_attempts_latency():
    seg = ScriptedSegment([True], latency=0.25)
    c = make("replan", seg)
    assert c.update(situation(1.0, 0.1)) == 0.0  # posed at 1.0, ready at 1.25
    assert c.committed and c.blocked  # planning cannot be cut short, and holds the robot
    assert c.update(situation(1.2, 0.1)) == 0.0 and not seg.adopted
    assert c.update(situation(1.25, 0.1)) == 1.0
    assert seg.adopted[0][1] == 1.25


def test_an_unchanged_failed_problem_is_not_posed_again():
    seg = ScriptedSegment([False, True])
    c = make("replan", seg)
    c.update(situation(0.0, 0.1))
    assert len(seg.attempts) == 1 and c.failures == 1
    # long after the retry wait, the same stop and the same human: nothing is posed
    for k in range(1, 500):
        c.update(situation(k * 0.01 + 1.0, 0.1))
    assert len(seg.attempts) == 1
    # the human moves by more than the noise allowance: posed again, and it says why
    seg.human_x += 0.05
    c.update(situation(6.0, 0.1))
    assert len(seg.attempts) == 2
    assert seg.attempts[1].trigger.startswith("the human moved")


def test_retries_back_off_and_stop_after_the_cap():
    settings = OnlinePlanning()
    seg = ScriptedSegment([False] * (settings.max_failures + 3))
    c = make("replan", seg)
    t = 0.0
    posed = []
    for _ in range(2000):
        seg.human_x += 0.02  # a new problem every cycle
        before = len(seg.attempts)
        c.update(situation(t, 0.1))
        if len(seg.attempts) > before:
            posed.append(t)
        t += 0.01
    assert len(posed) == settings.max_failures
    waits = np.diff(posed)
    expected = [settings.retry_after(k) for k in range(1, settings.max_failures)]
    assert np.allclose(waits, expected, atol=0.011)
    assert waits[-1] == pytest.approx(settings.retry_max_wait, abs=0.011)


def test_a_virtual_collision_stops_and_decides_again():
    seg = ScriptedSegment([True, True])
    c = make("reconnect", seg)
    c.update(situation(0.0, 0.12))
    assert c.state == "following"
    # closer than R minus the noise allowance: a virtual collision
    assert c.update(situation(0.5, DIST.inflation - seg.noise_allowance - 0.001)) == 0.0
    assert [e[0] for e in seg.events] == ["virtual_collision"]
    assert c.state == "stopping" and c.blocked
    assert c.update(situation(0.6, 0.05)) == 0.0  # waits before trying again
    c.update(situation(0.5 + seg.online_planning.retry_after(1), 0.05))
    assert seg.attempts[-1].trigger == "virtual collision"


# -- alert, allowed contact, fail-safe -----------------------------------------------------
def test_alert_keeps_moving_whatever_the_separation():
    c = make("alert", ScriptedSegment([]))
    assert all(c.update(situation(0.0, d, False)) == 1.0 for d in (math.inf, 0.5, 0.1, 0.001))
    assert not CONTROLLERS.get("alert").reacts


def test_allowed_contact_holds_still_and_announces_contact():
    seg = ScriptedSegment([])
    c = make("allowed_contact", seg)
    assert c.update(situation(0.0, 0.0)) == 0.0
    c.terminate(1.0)
    assert [e[0] for e in seg.events] == ["contact_enabled", "contact_disabled"]


def test_fail_safe_always_stops_and_has_no_cost():
    c = make("fail_safe", ScriptedSegment([]))
    assert all(c.update(situation(0.0, d, False)) == 0.0 for d in (math.inf, 1.0, 0.0))
    assert not CONTROLLERS.get("fail_safe").costed
