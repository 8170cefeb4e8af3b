"""Semantic checks of a schema-valid task: references, files, compatibility, distances."""

from __future__ import annotations

from paci_cli.errors import Diagnostic
from paci_cli.registry import did_you_mean
from paci_cli.robots import RobotDescription
from paci_cli.spec.load import LoadedTask
from paci_cli.spec.targets import AnyTarget, LocationTarget
from paci_cli.techniques import tool_operation
from paci_cli.techniques.base import TechniqueSpec


def check_ids(loaded: LoadedTask) -> list[Diagnostic]:
    """Segment ids and obstacle names are unique."""
    out: list[Diagnostic] = []
    first: dict[str, int] = {}
    for i, segment in enumerate(loaded.task.segments):
        if segment.id in first:
            line = loaded.mark("segments", first[segment.id], "id").line
            out.append(
                loaded.diagnostic(
                    ("segments", i, "id"),
                    "duplicate-id",
                    f"segment id '{segment.id}' is used twice (first at line {line})",
                    "every segment needs its own id",
                )
            )
        else:
            first[segment.id] = i
    names: dict[str, int] = {}
    for i, obstacle in enumerate(loaded.task.scene.obstacles):
        if obstacle.name in names:
            out.append(
                loaded.diagnostic(
                    ("scene", "obstacles", i, "name"),
                    "duplicate-id",
                    f"obstacle name '{obstacle.name}' is used twice",
                )
            )
        names.setdefault(obstacle.name, i)
    return out


def check_locations(loaded: LoadedTask) -> list[Diagnostic]:
    """Every referenced location is defined in ``scene.locations``."""
    out: list[Diagnostic] = []
    known = list(loaded.task.scene.locations)
    for i, segment in enumerate(loaded.task.segments):
        refs: list[tuple[tuple[str | int, ...], AnyTarget | None]]
        refs = [(("start",), segment.plan.start_target())]
        refs += [(ref.path, ref.target) for ref in segment.plan.targets()]
        for path, target in refs:
            if isinstance(target, LocationTarget) and target.location not in known:
                close = did_you_mean(target.location, known)
                hint = (
                    f"did you mean '{close}'?"
                    if close
                    else (
                        "defined locations: " + ", ".join(known)
                        if known
                        else "define it under scene.locations"
                    )
                )
                out.append(
                    loaded.diagnostic(
                        ("segments", i, "plan", *path, "location"),
                        "unknown-location",
                        f"unknown location '{target.location}'",
                        hint,
                    )
                )
    return out


def check_files(loaded: LoadedTask) -> list[Diagnostic]:
    """Files a segment names exist (relative to the file that names them)."""
    out: list[Diagnostic] = []
    for i, segment in enumerate(loaded.task.segments):
        volumes = getattr(segment.plan, "volumes", None)
        if isinstance(volumes, str):
            base = loaded.base_dir("segments", i, "plan", "volumes")
            if not (base / volumes).is_file():
                out.append(
                    loaded.diagnostic(
                        ("segments", i, "plan", "volumes"),
                        "file-not-found",
                        f"volumes: no such file '{volumes}'",
                        "paths resolve from the folder of the task file that names them",
                    )
                )
    return out


def check_behaviors(loaded: LoadedTask) -> list[Diagnostic]:
    """A wait takes a behaviour for waits (human_contact), which supervises only waits."""
    from paci_cli.behaviors import BEHAVIORS

    out: list[Diagnostic] = []
    for_waits = [e.kind for e in BEHAVIORS if e.value.for_waits]
    for i, segment in enumerate(loaded.task.segments):
        is_wait = isinstance(segment.plan, tool_operation.Spec) and segment.plan.action == "wait"
        kind = segment.behavior.kind
        waits_only = type(segment.behavior).for_waits
        if is_wait and not waits_only:
            out.append(
                loaded.diagnostic(
                    ("segments", i, "behavior"),
                    "behavior-technique",
                    f"a wait is supervised by {' or '.join(for_waits)}, not {kind}",
                    f"write `behavior: {for_waits[0]}` (the operator may touch the still robot)",
                )
            )
        if waits_only and not is_wait:
            out.append(
                loaded.diagnostic(
                    ("segments", i, "behavior"),
                    "behavior-technique",
                    f"{kind} allows contact, so it supervises only waits, not "
                    f"{_what(segment.plan)}",
                    "use limited_time_stop or a robot_trajectory behaviour for moving segments",
                )
            )
    return out


def _what(plan: TechniqueSpec) -> str:
    if isinstance(plan, tool_operation.Spec):
        return f"{plan.technique} {plan.action}"
    return plan.technique


def check_distances(loaded: LoadedTask) -> list[Diagnostic]:
    """0 < emergency < t, R < t (d = t - R > 0, paper Fig. 10), alert >= t, per segment."""
    out: list[Diagnostic] = []
    defaults = loaded.task.defaults
    for i, segment in enumerate(loaded.task.segments):
        behavior = segment.behavior
        if type(behavior).for_waits:
            continue
        d = behavior.distances(
            defaults.reaction_distance,
            defaults.inflation_radius,
            defaults.emergency_distance,
            defaults.alert_distance,
        )

        def where(*fields: str, seg: int = i) -> tuple[str | int, ...]:
            """The first of ``fields`` the segment overrides, else the first set in defaults."""
            for name in fields:
                if getattr(loaded.task.segments[seg].behavior, name) is not None:
                    return ("segments", seg, "behavior", name)
            for name in fields:
                if _present(loaded, "defaults", name):
                    return ("defaults", name)
            return ("segments", seg, "behavior")

        if d.clearance <= 0:
            out.append(
                loaded.diagnostic(
                    where("inflation_radius", "reaction_distance"),
                    "clearance",
                    f"segment '{segment.id}': inflation radius R = {d.inflation:g} m is not "
                    f"smaller than the reaction distance t = {d.reaction:g} m "
                    f"(d = t - R = {d.clearance:g} m must be > 0)",
                    "a stopped robot would already be inside the inflated obstacle; "
                    "lower R or raise t",
                )
            )
        if d.emergency >= d.reaction:
            out.append(
                loaded.diagnostic(
                    where("emergency_distance", "reaction_distance"),
                    "distance-order",
                    f"segment '{segment.id}': emergency distance {d.emergency:g} m is not "
                    f"smaller than the reaction distance t = {d.reaction:g} m",
                    "the robot must react before the fail-safe takes over",
                )
            )
        if d.alert < d.reaction:
            out.append(
                loaded.diagnostic(
                    where("alert_distance", "reaction_distance"),
                    "distance-order",
                    f"segment '{segment.id}': alert distance {d.alert:g} m is smaller than "
                    f"the reaction distance t = {d.reaction:g} m",
                    "the alert should sound before the robot has to stop",
                )
            )
    return out


def _present(loaded: LoadedTask, *loc: str) -> bool:
    node: object = loaded.data
    for key in loc:
        if not isinstance(node, dict) or key not in node:
            return False
        node = node[key]
    return True


def check_gripper(loaded: LoadedTask, robot: RobotDescription) -> list[Diagnostic]:
    """Gripper widths lie within the gripper's range; tool operations need a gripper."""
    out: list[Diagnostic] = []
    for i, segment in enumerate(loaded.task.segments):
        plan = segment.plan
        if not isinstance(plan, tool_operation.Spec) or plan.action == "wait":
            continue
        if robot.gripper is None:
            out.append(
                loaded.diagnostic(
                    ("segments", i, "plan", "action"),
                    "no-gripper",
                    f"robot '{robot.name}' has no gripper to {plan.action}",
                    "describe it under robot.model.gripper",
                )
            )
            continue
        width = plan.width if plan.width is not None else 0.0
        g = robot.gripper
        if not g.min_width <= width <= g.max_width:
            out.append(
                loaded.diagnostic(
                    ("segments", i, "plan", "width"),
                    "gripper-range",
                    f"width {width:g} m is outside the gripper's range "
                    f"[{g.min_width:g}, {g.max_width:g}] m",
                    "widths are in metres (0.06 = 60 mm)" if width > 1.0 else None,
                )
            )
    return out
