"""paci report: plots read back as real pictures; the 3D replay renders in headless Chromium."""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest
from matplotlib.image import imread

from paci_cli.api import make_report, run_plan_files
from paci_cli.plan.io import write_plan
from paci_cli.run.loop import RunOptions
from tests.conftest import EXAMPLES
from tests.run.helpers import example_plan

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("report")
    plan, _ = example_plan()
    write_plan(plan, tmp / "a.plan.json")
    runs = []
    for case in ("case1", "case3"):
        run_plan_files(
            tmp / "a.plan.json",
            EXAMPLES / "traces" / f"{case}.csv",
            tmp / case,
            RunOptions(confirm_after=2.0),
        )
        runs.append(tmp / case)
    files = make_report(runs, tmp / "out", plan_path=tmp / "a.plan.json")
    return tmp / "out", files


def test_the_report_holds_every_plot_and_replay(report):
    out, files = report
    names = {f.name for f in files}
    assert {
        "cumulative_time.png",
        "costs_case3.png",
        "separation_case1.png",
        "index.html",
        "replay_case3.html",
    } <= names
    page = (out / "index.html").read_text()
    assert (
        "cumulative_time.png" in page and "transfer-A-C" in page and "stop_and_go→reconnect" in page
    )


@pytest.mark.parametrize("name", ["cumulative_time.png", "costs_case3.png", "separation_case3.png"])
def test_plots_are_real_pictures(report, name):
    pixels = imread(report[0] / name)
    assert pixels.shape[0] >= 400 and pixels.shape[1] >= 700
    assert pixels[..., :3].std() > 0.05


@pytest.mark.skipif(CHROMIUM is None, reason="needs Debian's chromium (.ci/run installs it)")
def test_the_3d_replay_renders_in_headless_chromium(report, tmp_path):
    page = report[0] / "replay_case3.html"
    shot = tmp_path / "shot.png"
    flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={tmp_path / 'profile'}",
        "--window-size=1000,750",
        "--virtual-time-budget=8000",
    ]
    subprocess.run(
        [CHROMIUM, *flags, f"--screenshot={shot}", page.as_uri()],
        check=True,
        capture_output=True,
        timeout=120,
    )
    dom = subprocess.run(
        [CHROMIUM, *flags, "--dump-dom", page.as_uri()],
        check=True,
        capture_output=True,
        text=True,
        timeout=120,
    ).stdout
    assert "gl-container" in dom and "case3: completed" in dom  # plotly drew its WebGL scene
    pixels = imread(shot)[..., :3]
    assert pixels.std() > 0.05
    # the robot's green and the operator's orange are on screen
    green = np.all(np.abs(pixels - np.array([0x1B, 0x9E, 0x77]) / 255) < 0.08, axis=-1).sum()
    orange = np.all(np.abs(pixels - np.array([0xD9, 0x5F, 0x02]) / 255) < 0.08, axis=-1).sum()
    assert green > 50 and orange > 50
