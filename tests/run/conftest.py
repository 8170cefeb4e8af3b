from __future__ import annotations

import pytest

from tests.run.helpers import example_plan


@pytest.fixture(scope="session")
def plan_a():
    return example_plan()[0]


@pytest.fixture(scope="session")
def robot_a():
    return example_plan()[1]
