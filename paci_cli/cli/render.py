"""Rich rendering shared by the commands."""

from __future__ import annotations

from rich.console import Console
from rich.table import Table

from paci_cli.spec.load import LoadedTask
from paci_cli.spec.targets import JointTarget, LocationTarget, PoseTarget
from paci_cli.techniques import tool_operation


def _target_text(target: object) -> str:
    if isinstance(target, LocationTarget):
        dx, dy, dz = target.offset
        return target.location + (f" +({dx:g}, {dy:g}, {dz:g})" if any(target.offset) else "")
    if isinstance(target, PoseTarget):
        return "pose (" + ", ".join(f"{v:g}" for v in target.pose.xyz) + ")"
    if isinstance(target, JointTarget):
        return "joints"
    return str(target)


def print_segment_table(loaded: LoadedTask, console: Console | None = None) -> None:
    """Print one row per segment: technique, what it does, behaviour, t and R."""
    if console is None:
        console = Console()
        if not console.is_terminal:
            console = Console(width=120)
    task = loaded.task
    table = Table(title=f"{task.name} ({loaded.display})", title_justify="left")
    for column in ("#", "id", "technique", "goal / action", "behavior", "t [m]", "R [m]"):
        table.add_column(column, justify="right" if column in ("#", "t [m]", "R [m]") else "left")
    d = task.defaults
    for i, segment in enumerate(task.segments, start=1):
        plan = segment.plan
        refs = plan.targets()
        if isinstance(plan, tool_operation.Spec):
            what = plan.action + (f" {plan.width * 1000:g} mm" if plan.width is not None else "")
        elif len(refs) == 1:
            what = _target_text(refs[0].target)
        else:
            what = f"{len(refs)} waypoints → {_target_text(refs[-1].target)}"
        dist = segment.behavior.distances(
            d.reaction_distance, d.inflation_radius, d.emergency_distance, d.alert_distance
        )
        contact = segment.behavior.kind == "human_contact"
        table.add_row(
            str(i),
            segment.id,
            plan.technique,
            what,
            segment.behavior.kind,
            "-" if contact else f"{dist.reaction:g}",
            "-" if contact else f"{dist.inflation:g}",
        )
    console.print(table)
