"""A study killed (SIGKILL) or interrupted (Ctrl-C) mid-trial continues when run again."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from paci_cli.tune.storage import load_study
from tests.tune.helpers import OBSTRUCT, SEGMENT, trials_of


@pytest.fixture(scope="module")
def plan_file():
    from tests.run.helpers import example_plan_file

    return example_plan_file()


def _command(plan, db):
    return [
        sys.executable,
        "-m",
        "paci_cli",
        "tune",
        str(plan),
        "--segment",
        SEGMENT,
        "--space",
        "d=0.02:0.10",
        "--space",
        "R=0.05:0.25",
        "--obstruct",
        OBSTRUCT,
        "--trials",
        "6",
        "--repeats",
        "3",
        "--batch",
        "2",
        "--seed",
        "7",
        "--workers",
        "1",
        "--study",
        f"sqlite:///{db}",
    ]


def _states(db) -> list[str]:
    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=30) as con:
            return [s for (s,) in con.execute("SELECT state FROM trials ORDER BY number")]
    except sqlite3.OperationalError:  # not created yet, or locked for a moment
        return []


ENV = {**os.environ, "PYTHONUNBUFFERED": "1"}


@pytest.fixture(scope="module")
def whole(plan_file, tmp_path_factory):
    """The study run in one go."""
    reference = tmp_path_factory.mktemp("whole") / "whole.db"
    subprocess.run(_command(plan_file, reference), check=True, env=ENV, capture_output=True)
    trials = trials_of(load_study(str(reference), "tune"))
    assert [state for _, state, _, _ in trials] == ["COMPLETE"] * 6
    return trials


@pytest.mark.slow
@pytest.mark.parametrize(("sig", "code"), [(signal.SIGKILL, -9), (signal.SIGINT, 130)])
def test_a_study_stopped_mid_trial_continues_with_no_trial_lost_or_duplicated(
    plan_file, whole, sig, code, tmp_path
):
    db = tmp_path / "stopped.db"
    process = subprocess.Popen(
        _command(plan_file, db), env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
    )
    deadline = time.monotonic() + 300  # a hang guard, not a timing expectation
    states: list[str] = []
    while time.monotonic() < deadline and process.poll() is None:
        states = _states(db)
        # mid-trial: a trial of the second batch done, the other still running
        if states.count("COMPLETE") == 3 and states.count("RUNNING") == 1:
            break
        time.sleep(0.02)  # polling the database, not synchronising by time
    assert process.poll() is None, "the study ended before it could be stopped"
    process.send_signal(sig)  # SIGKILL: nothing runs any handler; SIGINT: Ctrl-C
    assert process.wait(timeout=120) == code
    stopped = _states(db)
    assert stopped.count("RUNNING") >= 1 and stopped.count("COMPLETE") >= 3

    done = subprocess.run(_command(plan_file, db), env=ENV, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "interrupted re-run" in done.stdout
    assert trials_of(load_study(str(db), "tune")) == whole
