"""The pre-commit hook passes in a repository with other YAML and blocks a broken task file.

pre-commit itself runs the hook (its file selection, its argument passing), declared as in
.pre-commit-hooks.yaml; only the environment differs: the hook runs in this interpreter
(``language: system``) instead of a virtualenv pre-commit would build from the package index.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest
import yaml

from paci_cli.spec.detect import looks_like_task
from tests.conftest import CORPUS, ROOT, write

pytest.importorskip("pre_commit")
pytestmark = pytest.mark.skipif(shutil.which("git") is None, reason="needs git")

WORKFLOW = """\
name: ci
on: {push: {branches: [main]}}
jobs:
  test:
    runs-on: ubuntu-latest
    steps: [{uses: actions/checkout@v4}, {run: make test}]
"""
COMPOSE = "version: '3'\nservices: {db: {image: postgres}}\n"
BROKEN = """\
version: 1
name: broken
segments:
  - id: go
    plan: {technique: user_defined, goal: {joints: [0, 0, 0, 0, 0, 0]}, planer: PRM}
    behavior: limited_time_stop
"""


def hook_config() -> dict:
    """The shipped hook as a local hook run by this interpreter (no environment to build)."""
    (hook,) = yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text())
    entry = hook["entry"].replace("paci", f"{sys.executable} -m paci_cli", 1)
    local = {**hook, "entry": entry, "language": "system"}
    return {"repos": [{"repo": "local", "hooks": [local]}]}


def git(repo, *args):
    subprocess.run(["git", *args], cwd=repo, check=True, capture_output=True)


def pre_commit(repo, tmp_path):
    env = {**os.environ, "PRE_COMMIT_HOME": str(tmp_path / "cache"), "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, "-m", "pre_commit", "run", "--all-files", "--color", "never"],
        cwd=repo,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )


@pytest.fixture
def repo(tmp_path):
    repo = tmp_path / "cell"
    repo.mkdir()
    git(repo, "init", "-q")
    write(repo, ".pre-commit-config.yaml", yaml.safe_dump(hook_config()))
    write(repo, ".github/workflows/ci.yml", WORKFLOW)
    write(repo, "docker-compose.yaml", COMPOSE)
    write(repo, "tasks/cell.yaml", (CORPUS / "valid" / "minimal.yaml").read_text())
    return repo


def test_the_hook_passes_in_a_clean_repository_with_workflows(repo, tmp_path):
    git(repo, "add", "-A")
    result = pre_commit(repo, tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "paci validate" in result.stdout and "Passed" in result.stdout


def test_the_hook_blocks_a_broken_task_file(repo, tmp_path):
    write(repo, "tasks/broken.yaml", BROKEN)
    git(repo, "add", "-A")
    result = pre_commit(repo, tmp_path)
    assert result.returncode == 1
    assert "tasks/broken.yaml:5:" in result.stdout and "error[unknown-field]" in result.stdout
    assert "Failed" in result.stdout
    assert "ci.yml" not in result.stdout and "docker-compose" not in result.stdout


@pytest.mark.parametrize(
    "name,text,expected",
    [
        ("workflow.yml", WORKFLOW, False),
        ("compose.yaml", COMPOSE, False),
        (".pre-commit-config.yaml", "repos: []\n", False),
        ("empty.yaml", "", False),
        ("task.yaml", BROKEN, True),
        ("derived.yaml", "extends: a.yaml\nname: b\n", True),
        ("bad-yaml.yaml", "version: 1\nsegments: [\n", True),
        ("tagged.yaml", "Resources: !Ref Bucket\n", False),
    ],
)
def test_only_tasks_tells_task_files_from_other_yaml(tmp_path, name, text, expected):
    assert looks_like_task(write(tmp_path, name, text)) is expected
