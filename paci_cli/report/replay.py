"""A 3D replay of a run as one self-contained HTML file (plotly, its JavaScript inlined).

The robot is drawn as its joint chain (base, joints, tool centre point), the sensed human parts
as thick segments at the sample the robot used, the static scene as boxes and markers; frames
every 0.2 s of the run, with play/pause and a time slider.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np

from paci_cli.plan.model import Plan
from paci_cli.report.figures import RunData

FRAME_STEP = 0.2
"""Time between replay frames [s]."""


def _box_mesh(center: list[float], size: list[float]) -> dict[str, Any]:
    cx, cy, cz = center
    sx, sy, sz = (s / 2 for s in size)
    xs = [cx - sx, cx + sx, cx + sx, cx - sx, cx - sx, cx + sx, cx + sx, cx - sx]
    ys = [cy - sy, cy - sy, cy + sy, cy + sy, cy - sy, cy - sy, cy + sy, cy + sy]
    zs = [cz - sz] * 4 + [cz + sz] * 4
    i = [0, 0, 4, 4, 0, 0, 1, 1, 2, 2, 3, 3]
    j = [1, 2, 5, 6, 1, 5, 2, 6, 3, 7, 0, 4]
    k = [2, 3, 6, 7, 5, 4, 6, 5, 7, 6, 4, 7]
    return {"x": xs, "y": ys, "z": zs, "i": i, "j": j, "k": k}


def _sensed(path: Path) -> list[tuple[float, list[tuple[str, list[float], float]]]]:
    samples: dict[float, list[tuple[str, list[float], float]]] = {}
    if not path.exists():
        return []
    with path.open(encoding="utf-8") as handle:
        for row in csv.DictReader(handle):
            coords = [float(row[c]) for c in ("x1", "y1", "z1", "x2", "y2", "z2")]
            samples.setdefault(float(row["time"]), []).append(
                (row["part"], coords, float(row["radius"]))
            )
    return sorted(samples.items())


def replay_html(run: RunData, plan: Plan, robot: Any, out: Path) -> Path:
    """Write the replay of ``run`` (compiled from ``plan`` for ``robot``) to ``out``."""
    import pinocchio as pin
    import plotly.graph_objects as go

    from paci_cli.io import atomic_write_text

    times = [float(v) for v in run.telemetry["time"]]
    joints = [k for k in run.telemetry if k.startswith("q")]
    q_all = np.array([[float(v) for v in run.telemetry[j]] for j in joints]).T
    sensed = _sensed(run.path / "sensed.csv")
    data = robot.model.createData()
    frames = []
    indices = (
        list(range(0, len(times), max(1, round(FRAME_STEP / max(times[1] - times[0], 1e-9)))))
        if len(times) > 1
        else [0]
    )

    def chain(q: np.ndarray) -> np.ndarray:
        pin.forwardKinematics(robot.model, data, q)
        pin.updateFramePlacements(robot.model, data)
        points = [data.oMi[i].translation.copy() for i in range(robot.model.njoints)]
        points.append(data.oMf[robot.tool_frame_id].translation.copy())
        return np.array(points)

    def human_at(t: float) -> list[Any]:
        current: list[tuple[str, list[float], float]] = []
        for stamp, parts in sensed:
            if stamp > t + 1e-9:
                break
            current = parts
        traces = []
        for name, c, radius in current:
            traces.append(
                go.Scatter3d(
                    x=[c[0], c[3]],
                    y=[c[1], c[4]],
                    z=[c[2], c[5]],
                    mode="lines",
                    line={"width": max(4.0, radius * 120), "color": "#d95f02"},
                    name=name,
                    showlegend=False,
                )
            )
        return traces

    max_parts = max((len(p) for _, p in sensed), default=0)
    from paci_cli.kin.collision import ShapeOutlines

    outlines = ShapeOutlines(robot)  # the robot's collision shapes, as convex hulls of points

    def shapes_at(q: np.ndarray) -> list[Any]:
        return [
            go.Mesh3d(
                x=p[:, 0],
                y=p[:, 1],
                z=p[:, 2],
                i=t[:, 0],
                j=t[:, 1],
                k=t[:, 2],
                color="#1b9e77",
                opacity=0.3,
                name=name,
                showlegend=False,
                hoverinfo="name",
            )
            for name, p, t in outlines.at(q)
        ]

    def frame_data(k: int) -> list[Any]:
        points = chain(q_all[k])
        robot_trace = go.Scatter3d(
            x=points[:, 0],
            y=points[:, 1],
            z=points[:, 2],
            mode="lines+markers",
            line={"width": 12, "color": "#1b9e77"},
            marker={"size": 3},
            name="robot",
        )
        human = human_at(times[k])
        while len(human) < max_parts:  # frames keep the same number of traces
            human.append(go.Scatter3d(x=[None], y=[None], z=[None], mode="lines", showlegend=False))
        return [robot_trace, *human, *shapes_at(q_all[k])]

    traced = 1 + max_parts + len(outlines.shapes)
    for k in indices:
        label = f"{times[k]:.1f}"
        frames.append(go.Frame(data=frame_data(k), name=label, traces=list(range(traced))))
    scene_traces = []
    for o in plan.scene:
        if o.kind == "box":
            scene_traces.append(
                go.Mesh3d(
                    **_box_mesh(o.translation, o.dims), color="#bbbbbb", opacity=0.35, name=o.name
                )
            )
        else:
            scene_traces.append(
                go.Scatter3d(
                    x=[o.translation[0]],
                    y=[o.translation[1]],
                    z=[o.translation[2]],
                    mode="markers",
                    marker={"size": 6, "color": "#999999"},
                    name=o.name,
                )
            )
    figure = go.Figure(data=[*frame_data(indices[0]), *scene_traces], frames=frames)
    figure.update_layout(
        title=f"{run.name}: {run.summary['status']} in {run.summary['total_time']:.1f} s",
        scene={
            "aspectmode": "data",
            "xaxis_title": "x [m]",
            "yaxis_title": "y [m]",
            "zaxis_title": "z [m]",
        },
        updatemenus=[
            {
                "type": "buttons",
                "showactive": False,
                "buttons": [
                    {
                        "label": "play",
                        "method": "animate",
                        "args": [
                            None,
                            {
                                "frame": {"duration": int(FRAME_STEP * 1000), "redraw": True},
                                "fromcurrent": True,
                            },
                        ],
                    },
                    {
                        "label": "pause",
                        "method": "animate",
                        "args": [
                            [None],
                            {"frame": {"duration": 0, "redraw": False}, "mode": "immediate"},
                        ],
                    },
                ],
            }
        ],
        sliders=[
            {
                "currentvalue": {"prefix": "t = ", "suffix": " s"},
                "steps": [
                    {
                        "label": f.name,
                        "method": "animate",
                        "args": [
                            [f.name],
                            {"frame": {"duration": 0, "redraw": True}, "mode": "immediate"},
                        ],
                    }
                    for f in frames
                ],
            }
        ],
        margin={"l": 0, "r": 0, "t": 40, "b": 0},
    )
    html = figure.to_html(include_plotlyjs=True, full_html=True, div_id="replay")
    atomic_write_text(out, html)
    return out
