"""Faults of the environment and signals (issue 16): a sentence and exit 1, nothing partial.

Full and read-only disks are real: a tmpfs of a few KB mounted for the test (skipped where
mounting is not allowed). Kills at every step of finishing a run directory are simulated in a
subprocess that stops dead (``os._exit``) at the k-th rename, for every k.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from typer.testing import CliRunner

from paci_cli.api import compile_task
from paci_cli.cli.app import app
from paci_cli.run.recorder import RUN_FILES

ROOT = Path(__file__).resolve().parent.parent.parent
SEEDS = ROOT / "tests" / "fuzz" / "seeds"
TRACE = SEEDS / "trace.csv"
runner = CliRunner()


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("plan") / "small.plan.json"
    compile_task(SEEDS / "small_task.yaml", out)
    return out


def _mount(folder: Path, options: str) -> bool:
    folder.mkdir(parents=True, exist_ok=True)
    done = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(folder)], capture_output=True
    )
    return done.returncode == 0


@contextlib.contextmanager
def _disk(folder: Path, kind: str) -> Iterator[Path]:
    if shutil.which("mount") is None or not _mount(folder, "size=16k"):
        pytest.skip("cannot mount a tmpfs here")
    try:
        if kind == "full":
            with contextlib.suppress(OSError), open(folder / "filler", "wb") as handle:
                while True:
                    handle.write(b"x" * 1024)
                    handle.flush()
        else:
            subprocess.run(["mount", "-o", "remount,ro", str(folder)], check=True)
        yield folder
    finally:
        subprocess.run(["umount", str(folder)], check=False)


def _commands(plan: Path, out: Path) -> dict[str, list[str]]:
    return {
        "compile": ["compile", str(SEEDS / "small_task.yaml"), "-o", str(out / "p.json"), "-q"],
        "run": ["run", str(plan), "--human", str(TRACE), "--out", str(out / "run"), "-q"],
        "hov build": ["hov", "build", str(TRACE), "-o", str(out / "v.yaml")],
    }


@pytest.mark.parametrize("kind", ["full", "read-only"])
@pytest.mark.parametrize("command", ["compile", "run", "hov build"])
def test_a_full_or_read_only_disk_is_a_sentence_and_leaves_no_litter(
    plan_file: Path, tmp_path: Path, kind: str, command: str
) -> None:
    with _disk(tmp_path / "disk", kind) as disk:
        before = sorted(p.name for p in disk.iterdir())
        args = _commands(plan_file, disk)[command]
        result = runner.invoke(app, [*args, "--confirm-after", "0.5"] if command == "run" else args)
        after = sorted(p.name for p in disk.iterdir())
    assert result.exit_code == 1, result.output
    reason = "the disk is full" if kind == "full" else "the file system is read-only"
    assert reason in result.output and "internal error" not in result.output
    assert after == before  # no partial output, no .partial-* folder, no stray files


def test_an_output_name_that_is_a_folder_or_a_file_is_refused_before_work(
    plan_file: Path, tmp_path: Path
) -> None:
    folder = tmp_path / "taken"
    folder.mkdir()
    compiled = runner.invoke(app, ["compile", str(SEEDS / "small_task.yaml"), "-o", str(folder)])
    assert compiled.exit_code == 1 and "it is a folder" in compiled.output
    built = runner.invoke(app, ["hov", "build", str(TRACE), "-o", str(folder)])
    assert built.exit_code == 1 and "it is a folder" in built.output
    assert list(folder.iterdir()) == []
    file = tmp_path / "file"
    file.write_text("mine\n", encoding="utf-8")
    ran = runner.invoke(app, ["run", str(plan_file), "--human", str(TRACE), "--out", str(file)])
    assert ran.exit_code == 1 and "a file has that name" in ran.output
    assert file.read_text(encoding="utf-8") == "mine\n"
    (folder / "notes.txt").write_text("keep me\n", encoding="utf-8")
    ran = runner.invoke(app, ["run", str(plan_file), "--human", str(TRACE), "--out", str(folder)])
    assert ran.exit_code == 1 and "holds other files" in ran.output
    assert sorted(p.name for p in folder.iterdir()) == ["notes.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file", "taken"]


_KILLER = """
import os, shutil, sys
import paci_cli.io as pio
limit = int(sys.argv[1])
count = [0]
def counted(function):
    def wrapper(*args, **kwargs):
        count[0] += 1
        if count[0] > limit:
            os._exit(9)
        return function(*args, **kwargs)
    return wrapper
os.replace = counted(os.replace)
pio._exchange = counted(pio._exchange)
shutil.rmtree = counted(shutil.rmtree)
sys.argv = ["paci", *sys.argv[2:]]
from paci_cli.cli.app import main
main()
"""


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_a_kill_at_any_step_of_finishing_never_mixes_two_runs(
    plan_file: Path, tmp_path: Path
) -> None:
    other = tmp_path / "other.csv"
    text = TRACE.read_text(encoding="utf-8").replace("0.4000,0.1500,0.3000", "0.4500,0.1500,0.3000")
    other.write_text(text, encoding="utf-8")
    runs = {}
    for name, trace in (("old", TRACE), ("new", other)):
        out = tmp_path / name
        args = ["run", str(plan_file), "--human", str(trace), "--out", str(out), "-q"]
        assert runner.invoke(app, [*args, "--confirm-after", "0.5"]).exit_code == 0
        runs[name] = _snapshot(out)
    assert runs["old"] != runs["new"] and set(runs["old"]) == RUN_FILES
    outcomes = set()
    for limit in range(6):
        target = tmp_path / f"k{limit}"
        shutil.copytree(tmp_path / "old", target)
        args = ["run", str(plan_file), "--human", str(other), "--out", str(target), "-q"]
        done = subprocess.run(
            [sys.executable, "-c", _KILLER, str(limit), *args, "--confirm-after", "0.5"],
            cwd=ROOT,
            capture_output=True,
            timeout=300,
        )
        assert done.returncode in (0, 9), done.stderr
        state = _snapshot(target)
        assert state in (runs["old"], runs["new"]), f"kill after {limit} renames mixed two runs"
        outcomes.add((done.returncode, state == runs["new"]))
        shutil.rmtree(target)
    assert (0, True) in outcomes and (9, False) in outcomes


def test_sigterm_ends_a_run_like_ctrl_c_with_a_valid_run_directory(
    plan_file: Path, tmp_path: Path
) -> None:
    out = tmp_path / "run"
    trace = tmp_path / "blocking.csv"  # a forearm within t of the robot from the start
    row = "forearm,0.2000,-0.2000,0.5000,0.2000,0.2000,0.5000,0.0450,"
    trace.write_text(f"{TRACE.read_text().splitlines()[0]}\n0.000,{row}\n1.000,{row}\n")
    args = ["run", str(plan_file), "--human", str(trace), "--out", str(out), "-q"]
    waiting = ["--behavior", "reach=unlimited_time_stop", "--max-time", "1e6"]  # waits for ever
    process = subprocess.Popen(
        [sys.executable, "-m", "paci_cli", *args, *waiting, "--sensor-noise", "0"],
        cwd=ROOT,
        stderr=subprocess.PIPE,
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and process.poll() is None:
        staged = list(tmp_path.glob(".run.partial-*/events.jsonl"))
        if staged and '"stop"' in staged[0].read_text(encoding="utf-8", errors="replace"):
            break
        time.sleep(0.01)  # polling a file for a condition, not a fixed wait
    process.send_signal(signal.SIGTERM)
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == 130, stderr
    assert b"Traceback" not in stderr
    assert {p.name for p in out.iterdir()} == RUN_FILES
    assert '"status": "interrupted"' in (out / "summary.json").read_text(encoding="utf-8")
    assert not list(tmp_path.glob(".run.*"))


def test_writing_into_a_closed_pipe_ends_quietly(tmp_path: Path) -> None:
    read, write = os.pipe()
    os.close(read)
    task = ROOT / "examples" / "customization_a.yaml"
    done = subprocess.run(
        [sys.executable, "-m", "paci_cli", "segments", "--json", str(task)],
        cwd=ROOT,
        stdout=write,
        stderr=subprocess.PIPE,
        timeout=120,
    )
    os.close(write)
    assert done.returncode in (0, 141) and done.stderr == b""


def test_crash_logs_in_the_same_second_keep_both_tracebacks() -> None:
    from paci_cli.cli.boundary import _crash_log

    logs = []
    for k in range(2):
        try:
            raise RuntimeError(f"crash {k}")
        except RuntimeError:
            logs.append(_crash_log())
    assert logs[0] is not None and logs[1] is not None and logs[0] != logs[1]
    assert "crash 0" in logs[0].read_text() and "crash 1" in logs[1].read_text()
    for log in logs:
        log.unlink()
