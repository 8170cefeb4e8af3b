"""The ISO/TS 15066 protective separation distance against hand-computed examples."""

from __future__ import annotations

import math

import pytest

from paci_cli.human.sensor import SensorOptions
from paci_cli.sweep.separation import SeparationParameters, protective_distance


def test_a_hand_computed_example_term_by_term():
    # T_r = 1/20 Hz + 0.04 s latency + 1/100 Hz control = 0.1 s; T_s = 0.3 s; v_r = 1 m/s
    # S_h = 1.6 (0.1 + 0.3) = 0.64; S_r = 1.0 * 0.1 = 0.1; S_s = 1.0 * 0.3 / 2 = 0.15
    # C = 0.2 (ISO 13855 hand intrusion, rounded), Z_d = 0.1, Z_r = 0.02 → S_p = 1.21 m
    sp = protective_distance(
        SeparationParameters(
            human_speed=1.6, intrusion=0.2, robot_uncertainty=0.02, sensor_uncertainty=0.1
        ),
        robot_speed=1.0,
        stopping_time=0.3,
        sensor=SensorOptions(rate=20.0, noise=0.0, latency=0.04),
        control_rate=100.0,
    )
    assert sp.reaction_time == pytest.approx(0.1)
    assert (sp.human, sp.robot_reaction, sp.robot_stopping) == pytest.approx((0.64, 0.1, 0.15))
    assert (sp.intrusion, sp.sensor, sp.robot_position) == pytest.approx((0.2, 0.1, 0.02))
    assert sp.total == pytest.approx(1.21)


def test_the_paper_settings_with_the_sensor_noise_as_position_uncertainty():
    # 5 Hz, ±1 cm, no latency, 100 Hz: T_r = 0.21 s; v_r = 0.5 m/s, T_s = 0.3 s
    # S_h = 1.6 * 0.51 = 0.816; S_r = 0.105; S_s = 0.075; Z_d = √3 · 0.01; Z_r = 0.005
    sp = protective_distance(
        SeparationParameters(),
        robot_speed=0.5,
        stopping_time=0.3,
        sensor=SensorOptions(rate=5.0, noise=0.01, latency=0.0),
        control_rate=100.0,
    )
    expected = 0.816 + 0.105 + 0.075 + 0.0 + math.sqrt(3) * 0.01 + 0.005
    assert sp.total == pytest.approx(expected)


def test_a_robot_at_rest_leaves_only_the_humans_approach_and_the_uncertainties():
    sp = protective_distance(
        SeparationParameters(human_speed=2.0, robot_uncertainty=0.0, sensor_uncertainty=0.0),
        robot_speed=0.0,
        stopping_time=0.0,
        sensor=SensorOptions(rate=10.0, noise=0.0),
        control_rate=1000.0,
    )
    assert sp.total == pytest.approx(2.0 * (0.1 + 0.001))
