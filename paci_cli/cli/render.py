"""Rich rendering shared by the commands."""

from __future__ import annotations

from typing import TYPE_CHECKING

from rich.console import Console
from rich.table import Table

from paci_cli.spec.load import LoadedTask
from paci_cli.spec.targets import JointTarget, LocationTarget, PoseTarget
from paci_cli.techniques import tool_operation

if TYPE_CHECKING:
    from paci_cli.plan.model import Plan


def _console(console: Console | None) -> Console:
    if console is not None:
        return console
    console = Console(markup=False)  # "[m]" in a header or a name is text, not a style
    return console if console.is_terminal else Console(width=120, markup=False)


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
    console = _console(console)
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


def print_plan_table(plan: Plan, console: Console | None = None) -> None:
    """One row per plan segment: kind, technique, planner, planning time, duration."""
    console = _console(console)
    table = Table(title=f"plan of {plan.task.name}", title_justify="left")
    columns = ("#", "id", "kind", "technique", "planner", "planning [ms]", "duration [s]")
    for column in columns:
        numeric = column in ("#", "planning [ms]", "duration [s]")
        table.add_column(column, justify="right" if numeric else "left")
    for s in plan.segments:
        st = s.stats
        planner = st.planner or ("straight" if st.straight_line else "waypoints")
        if s.kind == "tool" and s.tool is not None:
            planner = s.tool.action
        planning = (st.ik_s + st.planning_s + st.shortening_s + st.retiming_s) * 1000
        duration = (
            "wait"
            if s.tool is not None and s.tool.action == "wait"
            else f"{s.nominal_duration:.2f}"
        )
        table.add_row(
            str(s.index + 1), s.id, s.kind, s.technique, planner, f"{planning:.1f}", duration
        )
    console.print(table)


def print_sweep_table(summary: list[dict[str, object]], console: Console | None = None) -> None:
    """One row per grid point: parameters, t - S_p, executions by status, mean ± interval."""
    console = _console(console)
    if not summary:
        console.print("no executions")
        return
    from paci_cli.sweep.stats import MIN_COMPLETED

    params = [k for k in summary[0] if k not in ("point", "t") and k != "executions"]
    params = params[: params.index("completed")] if "completed" in params else []
    table = Table(
        title="execution time of completed executions per grid point [s]", title_justify="left"
    )
    headers = (*params, "t", "t − S_p", "ok/fail-safe/other", "mean", "95 % interval")
    for column in (*headers, "stop sep.", "stopped", "detour"):
        table.add_column(column, justify="right")

    def number(value: object, fmt: str) -> str:
        x = float(str(value))
        return "–" if x != x else format(x, fmt)

    for row in summary:
        few = str(row["few"]) == "True"
        interval = f"{number(row['ci95_low'], '.2f')}–{number(row['ci95_high'], '.2f')}"
        table.add_row(
            *(f"{float(str(row[p])):g}" for p in params),
            f"{float(str(row['t'])):g}",
            number(row["t_minus_s_p"], "+.3f"),
            f"{row['completed']}/{row['failsafe']}/{row['other']}",
            number(row["mean_time"], ".2f"),
            f"few (<{MIN_COMPLETED})" if few else interval,
            number(row["mean_first_stop_separation"], ".3f"),
            number(row["mean_stopped_time"], ".2f"),
            number(row["mean_detour_time"], ".2f"),
        )
    console.print(table)
