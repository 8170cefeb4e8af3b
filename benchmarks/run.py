"""paci benchmarks: ``make bench`` runs them all, prints the table and writes results.json.

Every figure is named for what it measures, as the user runs it (whole commands, or the API a
command calls in a warm process), with the median and p95 over interleaved repeats, CPU and
wall time, failures counted, and the goal of issue 14 beside it (docs/benchmarks.md).

    python benchmarks/run.py --out benchmarks/results.json     # everything (make bench)
    python benchmarks/run.py --quick                           # a smoke run, printed only
    python benchmarks/run.py --only compile,cli --quick        # some groups
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # run as a script: the benchmarks package beside paci_cli
    sys.path.insert(0, str(ROOT))


@dataclass(frozen=True)
class Group:
    """Figures measured together: where they go in results.json and how to measure them.

    Attributes:
        section: top-level key of results.json.
        key: key inside the section (``None``: the figures are merged into the section).
        measure: called with (repeats, quick); returns the figures.
        repeats: interleaved repeats of a full run, and of ``--quick``.
        quick: whether ``--quick`` runs it at all.
    """

    section: str
    key: str | None
    measure: Callable[[int, bool], dict[str, Any]]
    repeats: tuple[int, int]
    quick: bool = True


def _groups() -> dict[str, Group]:
    from benchmarks import commands, compiling, edo, reference, running

    return {
        "cli": Group("cli", None, lambda n, q: commands.cli_figures(n), (9, 2)),
        "run_cli": Group("cli", "run_case3", lambda n, q: commands.run_case3_command(n), (5, 1)),
        "compile": Group("compile", None, lambda n, q: compiling.compile_figures(n), (21, 2)),
        "slope": Group(
            "compile", "per_segment", lambda n, q: compiling.per_segment_slope(n), (9, 2)
        ),
        "ompl_ratio": Group(
            "compile",
            "blocked_path_length_ratio",
            lambda n, q: compiling.blocked_path_length_ratio(n),
            (10, 2),
        ),
        "hov": Group("hov", "compile_over_a", lambda n, q: compiling.hov_ratio(n), (9, 2)),
        "case3": Group("run", None, lambda n, q: running.case3_figures(n), (9, 2)),
        "latency": Group(
            "run",
            None,
            lambda n, q: running.online_latency(n, (0.05, 0.15) if q else running.RADII),
            (20, 2),
        ),
        "campaign": Group(
            "sweep",
            "paper_campaign",
            lambda n, q: commands.sweep_paper_campaign(n, q),
            (3, 1),
            quick=False,
        ),
        "sweep_in_process": Group(
            "sweep", "in_process", lambda n, q: reference.bench_sweep(q), (1, 1), quick=False
        ),
        "kinematics": Group(
            "foundation", "kinematics", lambda n, q: reference.bench_kinematics(), (1, 1)
        ),
        "limits": Group(
            "run", "limits", lambda n, q: reference.bench_limits(4 if q else 24), (1, 1)
        ),
        "edo": Group("edo", None, lambda n, q: edo.bench_edo(), (1, 1), quick=False),
        "hov_check": Group("hov", None, lambda n, q: reference.bench_hov(), (1, 1), quick=False),
        "robots": Group("robots", None, lambda n, q: reference.bench_robots(), (1, 1), quick=False),
    }


def _figures(results: dict[str, Any], prefix: str = "") -> list[tuple[str, dict[str, Any]]]:
    """Every figure (a mapping with ``what`` and ``goal``) in results, with its dotted name."""
    found = []
    for key, value in results.items():
        if isinstance(value, dict):
            name = f"{prefix}{key}"
            if "what" in value and "goal" in value:
                found.append((name, value))
            else:
                found += _figures(value, name + ".")
    return found


def _summary(results: dict[str, Any]) -> list[dict[str, Any]]:
    return [
        {
            "figure": name,
            "value": f.get("value"),
            "unit": f.get("unit"),
            "goal": f.get("goal"),
            "met": f.get("met"),
            "basis": f.get("basis"),
            "failures": f.get("failures", 0),
        }
        for name, f in _figures(results)
        if name != "summary"
    ]


def print_table(rows: list[dict[str, Any]]) -> None:
    """The figures, their goals and whether they are met (rich)."""
    from rich.console import Console
    from rich.table import Table

    table = Table(title="paci benchmarks (docs/benchmarks.md)")
    for column in ("figure", "value", "goal", "met", "basis", "failed"):
        table.add_column(column, justify="right" if column in ("value", "failed") else "left")
    for row in rows:
        value = row["value"]
        shown = "—" if value is None else f"{value:.4g} {row['unit']}"
        met = {True: "[green]yes[/]", False: "[red]no[/]", None: "—"}[row["met"]]
        goal = "—" if row["goal"] is None else f"{row['goal']} {row['unit']}"
        table.add_row(
            row["figure"], shown, goal, met, row["basis"] or "", str(row["failures"] or 0)
        )
    Console(width=None if sys.stdout.isatty() else 160).print(table)


def _write(path: Path, results: dict[str, Any]) -> None:
    from paci_cli.io import atomic_write_text

    atomic_write_text(path, json.dumps(results, indent=2, default=str) + "\n")


def main(argv: list[str] | None = None) -> int:
    """Run the selected groups; print the table; write the JSON atomically."""
    groups = _groups()
    parser = argparse.ArgumentParser(
        description="paci benchmarks (docs/benchmarks.md)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="groups: " + ", ".join(groups),
    )
    parser.add_argument("--out", type=Path, help="results file (default: print only)")
    parser.add_argument("--quick", action="store_true", help="few repeats: a smoke run")
    parser.add_argument("--only", help="comma-separated groups to run (default: all)")
    parser.add_argument("--repeats", type=int, help="repeats of every group (override)")
    args = parser.parse_args(argv)
    chosen = list(groups) if args.only is None else [g.strip() for g in args.only.split(",")]
    unknown = [g for g in chosen if g not in groups]
    if unknown:
        print(
            f"error[bench-group]: no benchmark group {', '.join(unknown)}\n"
            f"hint: the groups are {', '.join(groups)}",
            file=sys.stderr,
        )
        return 1
    if args.repeats is not None and args.repeats < 1:
        print("error[bench-repeats]: --repeats must be at least 1", file=sys.stderr)
        return 1
    committed = ROOT / "benchmarks" / "results.json"
    if (args.quick or args.only) and args.out is not None and args.out.resolve() == committed:
        print(
            f"error[bench-partial]: a partial run (--quick, --only) would replace {committed}\n"
            "hint: leave out --out to print the table only, or give another --out",
            file=sys.stderr,
        )
        return 1
    if args.quick and args.only is None:
        chosen = [g for g in chosen if groups[g].quick]
    results: dict[str, Any] = {
        "machine": {
            "python": platform.python_version(),
            "processor": platform.processor() or platform.machine(),
            "cpus": os.cpu_count(),
            "load_average_at_start": os.getloadavg(),
        },
        "settings": {"quick": args.quick, "groups": chosen, "repeats": args.repeats},
    }
    failed: list[str] = []
    began = time.perf_counter()
    try:
        for name in chosen:
            group = groups[name]
            repeats = args.repeats or group.repeats[1 if args.quick else 0]
            print(f"[bench] {name} ({repeats} repeats) …", file=sys.stderr, flush=True)
            section = results.setdefault(group.section, {})
            try:
                measured = group.measure(repeats, args.quick)
            except Exception as error:  # one broken group does not lose the others
                failed.append(name)
                measured = {"error": f"{type(error).__name__}: {error}"}
                traceback.print_exc()
            if group.key is None:
                section.update(measured)
            else:
                section[group.key] = measured
    except KeyboardInterrupt:
        results["interrupted"] = True
        if args.out is not None:  # keep what finished, beside the results it must not replace
            _write(args.out.with_suffix(".partial.json"), results)
        raise
    results["machine"]["load_average_at_end"] = os.getloadavg()
    results["settings"]["wall_s"] = time.perf_counter() - began
    results["settings"]["failed_groups"] = failed
    results["summary"] = _summary(results)
    print_table(results["summary"])
    if args.out is not None:
        _write(args.out, results)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
