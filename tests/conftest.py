from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import settings

# Property tests are reproducible: the same examples on every run and machine.
settings.register_profile("paci", derandomize=True, print_blob=True)
settings.load_profile("paci")

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT / "tests" / "corpus"
EXAMPLES = ROOT / "examples"


@pytest.fixture(scope="session")
def edo():
    from paci_cli.kin.robot import load_robot
    from paci_cli.robots import builtin_description

    return load_robot(builtin_description("edo"))


@pytest.fixture(scope="session")
def edo_numeric():
    """The e.DO without its closed-form IK: exercises the numerical solver any URDF gets."""
    from paci_cli.kin.robot import load_robot
    from paci_cli.robots import builtin_description

    description = builtin_description("edo").model_copy(update={"analytic_ik": None})
    return load_robot(description)


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path
