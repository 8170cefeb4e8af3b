"""Whole commands as a user types them: start-up, imports, work and output included."""

from __future__ import annotations

import shlex
import subprocess
import tempfile
from itertools import count
from pathlib import Path
from typing import Any

from benchmarks.measure import (
    CASE3,
    ROOT,
    TASK_A,
    Goal,
    Samples,
    command,
    figure,
    interleaved,
    paci,
)


def cli_figures(repeats: int) -> dict[str, Any]:
    """``paci --help`` and a cold ``paci compile`` of customization A, interleaved."""
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        cases = {
            "help": lambda s: command([paci(), "--help"], s),
            "compile": lambda s: command(
                [paci(), "compile", str(TASK_A), "-o", str(tmp / "a.plan.json"), "--quiet"], s
            ),
        }
        runs = interleaved(cases, repeats)
    return {
        "help": figure(
            "`paci --help`: a whole process, start-up to exit",
            "s",
            runs["help"].summary()["wall"]["median"],
            "wall median",
            Goal("<=", 0.12),
            **runs["help"].summary(),
        ),
        "cold_compile_a": figure(
            "`paci compile examples/customization_a.yaml -o PLAN --quiet`: a whole process "
            "(start-up, imports, load, compile, write)",
            "s",
            runs["compile"].summary()["wall"]["median"],
            "wall median",
            Goal("<=", 0.8),
            **runs["compile"].summary(),
        ),
    }


def run_case3_command(repeats: int) -> dict[str, Any]:
    """``paci run`` of case 3 writing its run directory, a whole process."""
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        plan = tmp / "a.plan.json"
        subprocess.run([paci(), "compile", str(TASK_A), "-o", str(plan), "--quiet"], check=True)
        numbers = count()

        def once(samples: Samples) -> None:
            out = tmp / f"case3-{next(numbers)}"
            args = [paci(), "run", str(plan), "--human", str(CASE3), "--out", str(out)]
            command([*args, "--confirm-after", "2", "--quiet"], samples)

        runs = interleaved({"run": once}, repeats)
    return figure(
        "`paci run A.plan.json --human examples/traces/case3.csv --out DIR --confirm-after 2 "
        "--quiet`: a whole process, run directory written",
        "s",
        runs["run"].summary()["wall"]["median"],
        "wall median",
        None,
        **runs["run"].summary(),
    )


def sweep_paper_commands() -> list[list[str]]:
    """The ``paci`` commands of ``make sweep-paper``, as ``make -n`` prints them."""
    done = subprocess.run(
        ["make", "-n", "-s", "sweep-paper"], cwd=ROOT, check=True, capture_output=True, text=True
    )
    text = done.stdout.replace("\\\n", " ")
    commands = []
    for line in text.splitlines():
        words = shlex.split(line)
        if words and Path(words[0]).name == "paci":
            commands.append(words)
    if not commands:
        raise RuntimeError("make -n sweep-paper printed no paci command")
    return commands


def _in_folder(words: list[str], folder: Path, dask: int | None, quick: bool) -> list[str]:
    """A command of ``make sweep-paper`` writing under ``folder`` instead of ``out/``.

    With ``dask``, the sweep runs on a LocalCluster of that many processes; ``quick`` runs
    one execution per grid point instead of the recipe's repeats (a smoke run).
    """
    moved = [str(folder / w[len("out/") :]) if w.startswith("out/") else w for w in words]
    if moved[1] == "sweep":
        if quick and "--repeats" in moved:
            moved[moved.index("--repeats") + 1] = "1"
        if dask is not None:
            moved += ["--dask-local", str(dask)]
    return [paci(), *moved[1:]]


def _rows(folder: Path) -> list[str]:
    """The rows of the sweep's results.csv under ``folder``, sorted (completion order varies)."""
    found = sorted(folder.glob("*/results.csv"))
    if not found:
        return []
    return sorted(found[0].read_text().splitlines()[1:])


def _statuses(rows: list[str], header: str) -> dict[str, int]:
    import csv

    counts: dict[str, int] = {}
    for row in csv.DictReader([header, *rows]):
        counts[row["status"]] = counts.get(row["status"], 0) + 1
    return counts


def sweep_paper_campaign(repeats: int, quick: bool = False) -> dict[str, Any]:
    """``make sweep-paper``'s commands (compile, then the 900-execution sweep), whole.

    The pool (``--workers`` default: every core) and a Dask LocalCluster of 2 processes
    (``--dask-local 2``) take turns; each repeat writes a fresh output folder. The rows of the
    last pool and Dask runs are compared (sorted: they arrive in completion order).
    """
    recipe = sweep_paper_commands()
    last: dict[str, list[str]] = {}
    header = ""
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        numbers = count()

        def campaign(name: str, dask: int | None) -> Any:
            def once(samples: Samples) -> None:
                nonlocal header
                out = tmp / str(next(numbers))
                out.mkdir()
                parts = Samples()
                for words in recipe:
                    if not command(_in_folder(words, out, dask, quick), parts):
                        samples.failures += 1
                        samples.errors += parts.errors
                        return
                samples.wall.append(sum(parts.wall))
                samples.cpu.append(sum(parts.cpu))
                last[name] = _rows(out)
                results = sorted(out.glob("*/results.csv"))
                if results:
                    header = results[0].read_text().splitlines()[0]

            return once

        runs = interleaved(
            {"pool": campaign("pool", None), "dask": campaign("dask", 2)}, repeats, warmup=0
        )
    pool, dask = runs["pool"].summary(), runs["dask"].summary()
    executions = len(last.get("pool", []))
    rate = {
        k: (executions / v["wall"]["median"] if v["wall"]["median"] else None)
        for k, v in (("pool", pool), ("dask", dask))
    }
    ratio = rate["dask"] / rate["pool"] if rate["dask"] and rate["pool"] else None
    commands_text = [shlex.join(["paci", *w[1:]]) for w in recipe]
    scope = "one execution per grid point (--quick)" if quick else "900 executions"
    return {
        "pool": figure(
            "`make sweep-paper`'s commands as separate processes (compile A, then `paci sweep` "
            f"of {scope} on the local pool, every core): start to results written",
            "s",
            pool["wall"]["median"],
            "wall median",
            None if quick else Goal("<=", 8.0),
            commands=commands_text,
            executions=executions,
            executions_per_s=rate["pool"],
            statuses=_statuses(last.get("pool", []), header) if header else {},
            **pool,
        ),
        "dask_local_2": figure(
            "the same commands with `--dask-local 2` (a Dask LocalCluster of 2 processes, "
            "started and stopped by the command)",
            "s",
            dask["wall"]["median"],
            "wall median",
            None if quick else Goal("<=", 8.0),
            executions=len(last.get("dask", [])),
            executions_per_s=rate["dask"],
            **dask,
        ),
        "dask_over_pool_throughput": figure(
            "executions per second on the Dask LocalCluster / on the pool (medians)",
            "×",
            ratio,
            "wall median ratio",
            None if quick else Goal(">=", 0.9),
            rows_identical=bool(last.get("pool")) and last.get("pool") == last.get("dask"),
        ),
    }
