"""The sweep's finish in a helper process: the same files as written here, whatever happens."""

from __future__ import annotations

import csv
import io
import json
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from paci_cli.io import OutputError
from paci_cli.sweep.finisher import Finisher, FinishRequest, write_outputs

ROOT = Path(__file__).resolve().parents[1]

RESULTS = """point,repeat,seed,d,R,status,execution_time,stops,first_stop_separation,stopped_time,attempts,planning_time,detour_time,detour_length
0,0,11,0.02,0.05,completed,12.5,1,0.2,3.0,0,0,0,0
0,1,12,0.02,0.05,completed,13.1,1,0.21,3.5,0,0,0,0
0,2,13,0.02,0.05,completed,12.9,0,nan,0,0,0,0,0
1,0,14,0.02,0.15,completed,15.0,2,0.19,1.0,2,0.01,4.0,0.5
1,1,15,0.02,0.15,failsafe,9.0,1,0.1,0.5,1,0.01,0,0
1,2,16,0.02,0.15,completed,16.2,2,0.2,1.5,2,0.02,4.2,0.55
"""


def _request(out: Path) -> FinishRequest:
    records = list(csv.DictReader(io.StringIO(RESULTS)))
    extra = {0: {"t": 0.07, "margin": -1.1}, 1: {"t": 0.17, "margin": -1.0}}
    return FinishRequest(records, ["d", "R"], 11, extra, out, "A: transfer-A-C")


def _files(folder: Path) -> dict[str, bytes]:
    names = ("summary.csv", "execution_time.png", "execution_time.svg")
    return {name: (folder / name).read_bytes() for name in names}


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, object]:
    out = tmp_path_factory.mktemp("here")
    summary, _ = write_outputs(_request(out))
    return out, summary


def test_the_helper_writes_the_bytes_this_process_writes(reference, tmp_path: Path) -> None:
    here, summary = reference
    with Finisher() as finisher:
        assert finisher.helper
        got, files = finisher.finish(_request(tmp_path))
    assert got == summary
    assert [f.name for f in files] == ["summary.csv", "execution_time.png", "execution_time.svg"]
    assert _files(tmp_path) == _files(here)


def test_a_lost_helper_leaves_the_finish_to_this_process(reference, tmp_path: Path) -> None:
    here, summary = reference
    with Finisher() as finisher:
        pid = finisher._process.pid
        os.kill(pid, signal.SIGKILL)
        finisher._process.join(timeout=60)
        got, _ = finisher.finish(_request(tmp_path))
    assert got == summary
    assert _files(tmp_path) == _files(here)


def test_ctrl_c_reaches_the_executions_not_the_finish(reference, tmp_path: Path) -> None:
    here, _ = reference
    with Finisher() as finisher:
        os.kill(finisher._process.pid, signal.SIGINT)  # as the terminal does
        finisher.finish(_request(tmp_path))
        assert finisher._process is None  # reaped
    assert _files(tmp_path) == _files(here)


def test_a_finish_that_fails_fails_here_with_its_own_error(tmp_path: Path) -> None:
    blocked = tmp_path / "a-file"
    blocked.write_text("not a folder")
    with Finisher() as finisher, pytest.raises(OutputError, match="cannot write"):
        finisher.finish(_request(blocked))
    assert blocked.read_text() == "not a folder"


def test_a_sweep_refused_before_its_finish_leaves_no_helper_behind(tmp_path: Path) -> None:
    finisher = Finisher()
    process = finisher._process
    finisher.close()  # never asked: it had nothing to write
    assert process is not None and not process.is_alive()
    assert not list(tmp_path.iterdir())


def test_without_a_helper_the_finish_runs_here(reference, tmp_path: Path) -> None:
    here, summary = reference
    finisher = Finisher(early=False)
    assert not finisher.helper
    assert finisher.finish(_request(tmp_path))[0] == summary
    assert _files(tmp_path) == _files(here)


@pytest.mark.slow
def test_the_sweeps_process_never_imports_the_plotting(tmp_path: Path) -> None:
    code = f"""
        import json, sys
        from pathlib import Path
        from paci_cli.human.synth import Obstruction
        from paci_cli.sweep.study import SweepOptions, run_study
        from tests.run.helpers import example_plan_file
        seg = "transfer-A-C"
        options = SweepOptions(segments=(seg,), grid=("d=0.05", "R=0.1"), repeats=1, seed=3,
                               obstruction=Obstruction(seg, at=0.5, start=0.5, duration=2.0))
        result = run_study(example_plan_file(), Path({str(tmp_path)!r}), options)
        print(json.dumps({{"matplotlib": "matplotlib" in sys.modules,
                          "files": [p.name for p in result.files]}}))
    """
    done = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout.strip().splitlines()[-1])
    assert out["matplotlib"] is False
    assert "execution_time.png" in out["files"]
    assert (tmp_path / "execution_time.svg").stat().st_size > 0


def test_a_row_interrupted_while_it_is_written_is_kept(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from paci_cli.sweep.results import Expected, ResultsFile

    columns = ["point", "repeat", "seed", "status"]
    expected = {(0, 0): Expected(5, {}), (0, 1): Expected(6, {})}
    results = ResultsFile(tmp_path / "results.csv", columns, expected, resume=False)
    results.append({"point": 0, "repeat": 1, "seed": 6, "status": "completed"})

    def interrupted(fd: int) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr("paci_cli.sweep.results.os.fsync", interrupted)
    with pytest.raises(KeyboardInterrupt):
        results.append({"point": 0, "repeat": 0, "seed": 5, "status": "completed"})
    monkeypatch.undo()
    results.close()  # as the study does on Ctrl-C
    text = (tmp_path / "results.csv").read_text()
    assert text == "point,repeat,seed,status\n0,0,5,completed\n0,1,6,completed\n"
