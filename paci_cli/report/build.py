"""The report of runs: Fig. 8, Fig. 9, separation plots, 3D replays and an index page."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from paci_cli.kin.robot import RobotModel
    from paci_cli.plan.model import Plan


def build_report(
    runs: list[Path],
    out: Path,
    segment: str | None = None,
    plan: Plan | None = None,
    robot: RobotModel | None = None,
    pages: list[Path] | None = None,
) -> list[Path]:
    """Write the plots, the replays (when the plan and robot are given) and index.html.

    ``pages``: other pages of the folder to link from the index (tuning studies).

    Returns:
        The files written.
    """
    from paci_cli.report import figures
    from paci_cli.report.page import index_html

    data = [figures.read_run(r) for r in runs]
    names = [d.name for d in data]
    if len(set(names)) != len(names):  # runs of the same folder name in different places
        for k, d in enumerate(data):
            d.name = f"{k + 1}-{d.name}"
    if segment is not None:
        figures.check_segment(data, segment)  # before anything is written
    out.mkdir(parents=True, exist_ok=True)
    images = [figures.cumulative_time(data, out / "cumulative_time.png")] if data else []
    chosen = segment or (figures.busiest_segment(data) if data else None)
    for d in data:
        if chosen:
            images.append(figures.controller_costs(d, chosen, out / f"costs_{d.name}.png"))
        images.append(figures.separation(d, out / f"separation_{d.name}.png"))
    replays: list[Path] = []
    if plan is not None and robot is not None:
        from paci_cli.report.replay import replay_html

        for d in data:
            replays.append(replay_html(d, plan, robot, out / f"replay_{d.name}.html"))
    page = index_html(data, images, replays, out / "index.html", chosen or "", pages or [])
    return [*images, *replays, page]
