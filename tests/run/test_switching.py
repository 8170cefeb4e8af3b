"""The switching logic of a segment: cost order, margin, dwell, commitment, holding for obstacles."""

from __future__ import annotations

import math

import pytest

from paci_cli.plan.model import BehaviorRef, CostRef
from paci_cli.run.segment import SWITCH_DWELL, SWITCH_MARGIN, stop_distance
from tests.run.scripted import drive, segment_driver

INF = math.inf


def with_costs(segment, **costs):
    """Give a running segment another cost table (controllers unchanged)."""
    table = {name: (name, base, dist, delay) for name, base, dist, delay in segment._table}
    for name, (base, dist, delay) in costs.items():
        cost = CostRef(base=base, dist=dist, delay=delay)
        table[name] = (name, cost.base, cost.dist, cost.delay)
    segment._table = list(table.values())


def test_the_cheapest_controller_with_nobody_near_starts(plan_a, robot_a):
    _, seg = segment_driver(plan_a, robot_a, "transfer-A-C")
    assert seg.active_name == "stop_and_go"  # base 0 against reconnect 3.0 and replan 3.5
    _, seg = segment_driver(plan_a, robot_a, "retreat-C")  # non-restrictive
    assert seg.active_name == "alert"


def test_a_challenger_must_beat_the_active_cost_by_the_margin(plan_a, robot_a):
    _, seg = segment_driver(plan_a, robot_a, "transfer-A-C")
    # stop and go costs 0 + 0.05/d; make reconnect cheaper by less than the margin
    d = 0.5
    active_cost = 0.05 / d
    just_inside = active_cost - (SWITCH_MARGIN * active_cost + 0.01) + 0.001
    with_costs(seg, reconnect=(just_inside, 0.0, 0.0), replan=(10.0, 0.0, 0.0))
    assert set(drive(seg, [d] * 100)) == {"stop_and_go"}
    just_beyond = active_cost - (SWITCH_MARGIN * active_cost + 0.01) - 0.001
    with_costs(seg, reconnect=(just_beyond, 0.0, 0.0))
    assert drive(seg, [d] * 2, t0=1.0)[-1] == "reconnect"


def test_no_switch_within_the_dwell_of_the_last_one(plan_a, robot_a):
    _, seg = segment_driver(plan_a, robot_a, "transfer-A-C")
    with_costs(seg, reconnect=(-1.0, 0.0, 0.0), replan=(10.0, 0.0, 0.0))
    active = drive(seg, [1.0] * 10, t0=SWITCH_DWELL)  # stop and go active since 0
    assert active[0] == "reconnect"
    switched_at = seg.active_since
    # now stop and go is cheaper again, but reconnect has just taken over
    with_costs(seg, reconnect=(5.0, 0.0, 0.0))
    k_before = int((SWITCH_DWELL - 0.02) / 0.01)
    assert set(drive(seg, [1.0] * k_before, t0=switched_at + 0.01)) <= {"reconnect"}


def test_a_controller_following_its_own_detour_is_not_cut_short(plan_a, robot_a):
    _, seg = segment_driver(plan_a, robot_a, "transfer-A-C")
    replan = seg.controllers["replan"]
    seg.active_name, seg.active_since = "replan", -10.0
    replan.initialise(0.0)
    replan.state = "following"
    assert replan.committed
    with_costs(seg, stop_and_go=(-100.0, 0.0, 0.0))
    replan.update = lambda situation: 1.0  # keep following
    assert set(drive(seg, [1.0] * 50)) == {"replan"}


def test_a_robot_held_for_an_obstacle_is_not_handed_to_the_alert(plan_a, robot_a):
    """Non-restrictive: once stop and go holds the robot, it resumes by its own rule."""
    _, seg = segment_driver(plan_a, robot_a, "retreat-C")
    t = plan_a.segments[[s.id for s in plan_a.segments].index("retreat-C")]
    reaction = t.behavior.reaction_distance
    # the operator comes close: alert hands over to stop and go, which stops
    active = drive(seg, [1.0] * 40 + [0.05] * 200)
    assert active[-1] == "stop_and_go" and seg.controllers["stop_and_go"].blocked
    # back off past the cost crossover (alert cheaper again) but still within t: held
    held = drive(seg, [reaction - 0.01] * 100, t0=2.4)
    assert set(held) == {"stop_and_go"}
    assert seg.controllers["stop_and_go"].blocked
    # beyond t + hysteresis for the resume dwell: stop and go releases, then alert takes over
    after = drive(seg, [reaction + 0.05] * 200, t0=3.4)
    assert not seg.controllers["stop_and_go"].blocked
    assert after[-1] == "alert"


def test_stop_distance_is_t_or_the_crossover_into_stop_and_go(plan_a):
    by_id = {s.id: s for s in plan_a.segments}
    limited = by_id["transfer-A-C"].behavior
    assert stop_distance(limited) == limited.reaction_distance
    non_restrictive = by_id["retreat-C"].behavior
    a, s = non_restrictive.costs["alert"], non_restrictive.costs["stop_and_go"]
    crossover = ((1 - SWITCH_MARGIN) * a.dist - s.dist) / (
        s.base + 0.01 - (1 - SWITCH_MARGIN) * a.base
    )
    assert stop_distance(non_restrictive) == pytest.approx(
        min(non_restrictive.reaction_distance, crossover)
    )
    # a table whose crossover lies beyond t stops at t
    far = non_restrictive.model_copy(
        update={"costs": {**non_restrictive.costs, "alert": CostRef(base=0, dist=1.0, delay=0)}}
    )
    assert stop_distance(far) == far.reaction_distance


def test_stop_distance_without_stop_and_go_is_zero():
    restrictive = BehaviorRef(
        kind="robot_trajectory_restrictive",
        controllers=["alert"],
        costs={"alert": CostRef(base=0, dist=0.05, delay=0)},
        reaction_distance=0.15,
        inflation_radius=0.1,
        emergency_distance=0.03,
        alert_distance=0.3,
    )
    assert stop_distance(restrictive) == 0.0
