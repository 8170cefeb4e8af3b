"""Fuzzing the CLI's own code paths: task files (with extends and URDFs), plans, traces, volumes.

Every target draws its variants from a seeded mutator (structure-aware and byte-level), writes
them as files and runs the ``paci`` command a user would, in-process. The oracle
(:mod:`tests.fuzz.oracle`) fails on exit 3, any unexpected exit code, an uncaught exception, a
traceback, a refusal without a position, or a hang (a work bound, never the clock). The number of
variants is fixed per target, so the suite's cost is bounded by work; ``PACI_FUZZ_EXAMPLES=10000``
runs 10,000 variants of each.
"""

from __future__ import annotations

import json
import random
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest

from paci_cli.plan.io import content_hash
from tests.conftest import EXAMPLES
from tests.fuzz import mutators
from tests.fuzz.oracle import Outcome, examples, invoke, problems, report

SEEDS = Path(__file__).parent / "seeds"
TASK_A = (EXAMPLES / "customization_a.yaml").read_text(encoding="utf-8")
TASK_B = (EXAMPLES / "customization_b.yaml").read_text(encoding="utf-8")
ARM_TASK = (SEEDS / "arm_task.yaml").read_text(encoding="utf-8")
ARM_URDF = (SEEDS / "arm.urdf").read_text(encoding="utf-8")
TRACE = (SEEDS / "trace.csv").read_text(encoding="utf-8")
VOLUMES = (SEEDS / "volumes.yaml").read_text(encoding="utf-8")
BOXES = (SEEDS / "boxes.yaml").read_text(encoding="utf-8")

Findings = list[tuple[str, Outcome, list[str]]]


def _fuzz(
    count: int, tmp: Path, case: Callable[[random.Random, Path], list[tuple[Outcome, list[str]]]]
) -> None:
    """Run ``case`` for seeds 0..count-1 in its own folder; fail with every finding."""
    findings: Findings = []
    keep = tmp / "findings"
    for seed in range(count):
        folder = tmp / f"case-{seed}"
        folder.mkdir()
        found = case(random.Random(seed), folder)
        bad = [(o, f) for o, f in found if f]
        if bad:
            shutil.copytree(folder, keep / f"case-{seed}")
            findings += [(f"seed {seed}", o, f) for o, f in bad]
        shutil.rmtree(folder)
    assert not findings, report(findings, keep)


def _write(path: Path, text: str | bytes) -> Path:
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_bytes(text.encode("utf-8", errors="surrogateescape"))
    return path


def _run_problems(outcome: Outcome, names: list[str], run: Path) -> list[str]:
    """The oracle for ``paci run``: exit 1 is also a run that ended stalled or timed out."""
    summary = run / "summary.json"
    if outcome.exit_code == 1 and outcome.exception is None and summary.is_file():
        status = json.loads(summary.read_text(encoding="utf-8")).get("status")
        if status in ("stalled", "timeout") and "internal error" not in outcome.output:
            return []
    return problems(outcome, names, allowed=(0, 1, 4))


def _mutate_text(text: str, rng: random.Random) -> str | bytes:
    if rng.random() < 0.2:
        return mutators.byte_mutate(text.encode(), rng)
    return mutators.yaml_mutate(text, rng)


def _task_case(rng: random.Random, folder: Path) -> list[tuple[Outcome, list[str]]]:
    scenario = rng.choice(["a", "b-child", "b-parent", "urdf", "urdf-task"])
    a, b = folder / "customization_a.yaml", folder / "customization_b.yaml"
    task, urdf = folder / "task.yaml", folder / "arm.urdf"
    if scenario == "a":
        target = _write(a, _mutate_text(TASK_A, rng))
    elif scenario in ("b-child", "b-parent"):
        child = scenario == "b-child"
        _write(a, TASK_A if child else _mutate_text(TASK_A, rng))
        target = _write(b, _mutate_text(TASK_B, rng) if child else TASK_B)
    else:
        mutate_urdf = scenario == "urdf"
        _write(urdf, mutators.urdf_mutate(ARM_URDF, rng) if mutate_urdf else ARM_URDF)
        target = _write(task, ARM_TASK if mutate_urdf else _mutate_text(ARM_TASK, rng))
    names = [str(p) for p in (a, b, task, urdf)]
    outcomes = [invoke(["validate", str(target)])]
    if rng.random() < 0.3:
        outcomes.append(invoke(["segments", "--json", str(target)]))
    return [(o, problems(o, names)) for o in outcomes]


def test_task_files_with_extends_and_urdfs(tmp_path: Path) -> None:
    _fuzz(examples(120), tmp_path, _task_case)


@pytest.fixture(scope="module")
def small_plan(tmp_path_factory: pytest.TempPathFactory) -> dict[str, object]:
    from paci_cli.api import compile_task

    folder = tmp_path_factory.mktemp("plan")
    out = folder / "small.plan.json"
    compile_task(SEEDS / "small_task.yaml", out)
    data: dict[str, object] = json.loads(out.read_text(encoding="utf-8"))
    return data


def test_plan_files_resealed_or_damaged(small_plan: dict[str, object], tmp_path: Path) -> None:
    def case(rng: random.Random, folder: Path) -> list[tuple[Outcome, list[str]]]:
        plan, trace = folder / "plan.json", _write(folder / "trace.csv", TRACE)
        if rng.random() < 0.2:
            text = mutators.canonical_json(small_plan).encode()
            _write(plan, mutators.byte_mutate(text, rng))
        else:
            data = mutators.json_mutate(small_plan, rng)
            if isinstance(data, dict):
                data["content_sha256"] = content_hash(data)  # re-sealed, as a hostile user would
            _write(plan, mutators.canonical_json(data))
        names = [str(plan), str(trace), str(folder / "run")]
        shown = invoke(["plan", "show", str(plan)])
        found = [(shown, problems(shown, names))]
        if shown.exit_code == 0:
            args = ["run", str(plan), "--human", str(trace), "--out", str(folder / "run")]
            ran = invoke([*args, "--max-time", "8", "--confirm-after", "0.5", "--quiet"])
            found.append((ran, _run_problems(ran, names, folder / "run")))
        return found

    _fuzz(examples(60), tmp_path, case)


def test_traces(small_plan: dict[str, object], tmp_path: Path) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text(mutators.canonical_json(small_plan), encoding="utf-8")

    def case(rng: random.Random, folder: Path) -> list[tuple[Outcome, list[str]]]:
        text = mutators.csv_mutate(TRACE, rng)
        trace = _write(
            folder / "trace.csv",
            mutators.byte_mutate(text.encode(), rng) if rng.random() < 0.2 else text,
        )
        names = [str(trace), str(plan)]
        run = ["run", str(plan), "--human", str(trace), "--out", str(folder / "run")]
        ran = invoke([*run, "--max-time", "8", "--confirm-after", "0.5", "--quiet"])
        built = invoke(["hov", "build", str(trace), "-o", str(folder / "v.yaml")])
        return [(ran, _run_problems(ran, names, folder / "run")), (built, problems(built, names))]

    _fuzz(examples(60), tmp_path, case)


def test_volume_files(tmp_path: Path) -> None:
    def case(rng: random.Random, folder: Path) -> list[tuple[Outcome, list[str]]]:
        seed = rng.choice([VOLUMES, BOXES])
        volumes = _write(folder / "volumes.yaml", _mutate_text(seed, rng))
        shown = invoke(["hov", "show", str(volumes)])
        return [(shown, problems(shown, [str(volumes)]))]

    _fuzz(examples(150), tmp_path, case)
