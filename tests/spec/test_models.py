from __future__ import annotations

import math

import pytest

from paci_cli.behaviors import BEHAVIORS
from paci_cli.controllers import CONTROLLERS
from paci_cli.errors import TaskFileError
from paci_cli.formats.planners import PLANNERS
from paci_cli.spec.load import load_task
from paci_cli.techniques import TECHNIQUES
from tests.conftest import EXAMPLES, write

MINIMAL = """version: 1
name: t
{extra}segments:
  - id: s1
    plan: {{technique: user_defined, goal: {{joints: [10, 20, 30, 0, 40, 0]}}}}
    behavior: {behavior}
"""


def test_planner_list_matches_the_installed_ompl_wheel():
    import ompl.base as ob
    import ompl.geometric as og

    exposed = {
        name
        for name in dir(og)
        if isinstance(getattr(og, name), type) and issubclass(getattr(og, name), ob.Planner)
    }
    assert set(PLANNERS) == exposed


def test_degrees_are_held_in_radians(tmp_path):
    path = write(
        tmp_path,
        "t.yaml",
        MINIMAL.format(extra="units: {angles: deg}\n", behavior="limited_time_stop"),
    )
    task = load_task(path).task
    assert task.segments[0].plan.goal.joints == pytest.approx(
        [math.radians(v) for v in (10, 20, 30, 0, 40, 0)]
    )


def test_behavior_shorthand_equals_long_form(tmp_path):
    short = load_task(
        write(tmp_path, "a.yaml", MINIMAL.format(extra="", behavior="unlimited_time_stop"))
    )
    long = load_task(
        write(tmp_path, "b.yaml", MINIMAL.format(extra="", behavior="{kind: unlimited_time_stop}"))
    )
    assert short.task.segments[0].behavior == long.task.segments[0].behavior


def test_cost_overrides_merge_with_defaults(tmp_path):
    text = MINIMAL.format(
        extra="", behavior="{kind: limited_time_stop, costs: {replan: {base: 9}}}"
    )
    table = load_task(write(tmp_path, "t.yaml", text)).task.segments[0].behavior.cost_table()
    default = BEHAVIORS.get("limited_time_stop").default_costs
    assert table["replan"].base == 9
    assert table["replan"].dist == default["replan"].dist
    assert table["stop_and_go"] == default["stop_and_go"]


@pytest.mark.parametrize("kind", BEHAVIORS.kinds())
def test_every_behavior_costs_only_known_controllers(kind):
    spec = BEHAVIORS.get(kind)
    assert spec.controllers, kind
    assert set(spec.default_costs) == set(spec.controllers)
    assert all(c in CONTROLLERS for c in spec.controllers)
    assert "fail_safe" not in spec.controllers  # it overrides every behaviour instead


@pytest.mark.parametrize("kind", TECHNIQUES.kinds())
def test_every_technique_is_a_registered_union_member(kind, tmp_path):
    assert TECHNIQUES.get(kind).kind_name() == kind


def test_extends_merges_locations_and_segments_by_id():
    a = load_task(EXAMPLES / "customization_a.yaml").task
    b = load_task(EXAMPLES / "customization_b.yaml").task
    assert [s.id for s in a.segments] == [s.id for s in b.segments]
    assert b.scene.locations["A"] == a.scene.locations["A"]
    assert b.scene.locations["C"] != a.scene.locations["C"]
    assert b.segments[0].plan.goal.location == "D"
    assert b.segments[0].behavior == a.segments[0].behavior  # kept from A
    assert b.segments[4] == a.segments[4]
    assert b.name == "customization-b"


def test_positions_in_a_child_point_into_the_parent(tmp_path):
    write(tmp_path, "parent.yaml", MINIMAL.format(extra="", behavior="limited_tme_stop"))
    child = write(tmp_path, "child.yaml", "version: 1\nname: c\nextends: parent.yaml\n")
    with pytest.raises(TaskFileError) as err:
        load_task(child, "child.yaml")
    (diag,) = err.value.diagnostics
    assert diag.file == "parent.yaml"
    assert diag.line == 6
