from __future__ import annotations

from paci_cli.robots.edo import model


def test_committed_urdf_is_what_the_model_generates():
    committed = (model.HERE / "edo.urdf").read_text(encoding="utf-8")
    assert committed == model.urdf_text(), "run: python -m paci_cli.robots.edo.model"


def test_description_limits_match_the_model_constants():
    import math

    from paci_cli.robots import builtin_description

    description = builtin_description("edo")
    expected = [math.radians(v) for v in model.ACCELERATION_LIMITS_DEG]
    assert all(
        abs(a - b) < 1e-8 for a, b in zip(description.acceleration_limits, expected, strict=True)
    )
    assert description.gripper is not None
    assert (description.gripper.min_width, description.gripper.max_width) == (
        model.GRIPPER_MIN_WIDTH,
        model.GRIPPER_MAX_WIDTH,
    )
