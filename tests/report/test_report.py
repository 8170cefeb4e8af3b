"""paci report: plots read back as real pictures; the 3D replay renders in headless Chromium."""

from __future__ import annotations

import shutil
import subprocess
import sys

import pytest
from matplotlib.image import imread

from paci_cli.api import make_report, run_plan_files
from paci_cli.plan.io import write_plan
from paci_cli.run.loop import RunOptions
from tests.conftest import EXAMPLES, ROOT
from tests.run.helpers import example_plan

pytestmark = pytest.mark.slow  # runs two whole tasks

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
    # the robot's green and the operator's orange surfaces are on screen (shaded meshes: hues)
    r, g, b = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    green = ((g > r + 0.2) & (g > b + 0.05)).sum()
    orange = ((r > g + 0.2) & (g > b + 0.1)).sum()
    assert green > 500 and orange > 50


def test_plots_leave_matplotlib_s_global_state_alone(tmp_path):
    code = (
        "import sys, pathlib\n"
        "from paci_cli.report.figures import RunData, cumulative_time\n"
        "seg = [{'id': 'a', 'end': 1.0}, {'id': 'b', 'end': 2.5}]\n"
        "run = RunData('r', pathlib.Path('.'), {'segments': seg}, {}, [])\n"
        f"cumulative_time([run], pathlib.Path({str(tmp_path / 'c.png')!r}))\n"
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot switches backends'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT, timeout=300)
    assert imread(tmp_path / "c.png").shape[1] >= 700


def test_the_case_3_replay_draws_meshes_and_stays_small(report):
    out, _ = report
    page = (out / "replay_case3.html").read_text()
    assert (out / "replay_case3.html").stat().st_size <= 1_000_000
    assert 'src="plotly.min.js"' in page and (out / "plotly.min.js").stat().st_size > 1e6
    assert page.count('"type":"mesh3d"') >= 3 and '"name":"operator"' in page
    assert '"type":"scatter3d","mode":"lines' not in page  # no stick figure any more


def test_the_index_page_has_captions_and_units(report):
    page = (report[0] / "index.html").read_text()
    assert page.count("<figcaption>") == 5  # Fig. 8, and costs and separation of both runs
    assert "Cumulative execution time [s]" in page and "separation [m]" in page
    assert "<th>duration [s]</th>" in page and "<th>min separation [m]</th>" in page


def test_an_unknown_report_segment_is_a_located_error(report, tmp_path):
    from typer.testing import CliRunner

    from paci_cli.cli.app import app

    runs = report[0].parent
    argv = ["report", str(runs / "case3"), "-o", str(tmp_path / "r"), "--segment", "trasnfer-A-C"]
    result = CliRunner().invoke(app, argv)
    assert result.exit_code == 1
    assert result.output.splitlines()[:2] == [
        "--segment: error[run-option]: --segment trasnfer-A-C: no run has a segment 'trasnfer-A-C'",
        "    hint: did you mean 'transfer-A-C'?",
    ]
    assert not (tmp_path / "r").exists()  # nothing written


@pytest.mark.parametrize(
    "distances,levels,top",
    [([0.2, 0.9, float("nan")], [0.15, 0.1], 0.9), ([float("nan")], [0.15, 0.1], 0.15)],
)
def test_the_separation_axis_shows_every_sample(distances, levels, top):
    from paci_cli.report.figures import separation_top

    assert separation_top(distances, levels) > top
