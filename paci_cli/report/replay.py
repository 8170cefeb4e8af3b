"""A 3D replay of a run as an HTML page (plotly), the robot and the operator at their real size.

The robot is drawn as its collision capsules (and boxes) at their real radii, the sensed human
parts as capsules of their sensed radius at the sample the robot used, the static scene as
translucent shapes: what the distance the robot reacted to was measured between. The triangles
of each mesh are stored once; a frame (every FRAME_STEP of the run) holds only the vertices,
as float32. The page loads plotly's JavaScript from ``plotly.min.js`` beside it, written once
per report folder and shared by every replay, so a replay stays small and the folder works
offline.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np

from paci_cli.kin.robot import FloatArray
from paci_cli.plan.model import ObstacleRef, Plan
from paci_cli.report import meshes
from paci_cli.report.figures import RunData

FRAME_STEP = 0.4
"""Time between replay frames [s]."""
PLOTLY_JS = "plotly.min.js"
"""plotly's JavaScript, beside the replays."""
ROBOT_COLOR = "#1b9e77"
HUMAN_COLOR = "#d95f02"


def _sensed(path: Path) -> list[tuple[float, dict[str, tuple[list[float], float]]]]:
    """Samples of sensed.csv: (time [s], {part: (x1..z2 [m], radius [m])})."""
    samples: dict[float, dict[str, tuple[list[float], float]]] = {}
    if not path.exists():
        return []
    with path.open(encoding="utf-8") as handle:
        for row in csv.DictReader(handle):
            coords = [float(row[c]) for c in ("x1", "y1", "z1", "x2", "y2", "z2")]
            samples.setdefault(float(row["time"]), {})[row["part"]] = (coords, float(row["radius"]))
    return sorted(samples.items())


class RobotMesh:
    """The robot's collision capsules and boxes as one mesh, posed at any configuration.

    ``moving`` selects the shapes on a moving joint (the frames' mesh) or the ones fixed to
    the base (drawn once).
    """

    def __init__(self, robot: Any, moving: bool) -> None:
        import pinocchio as pin

        self._pin = pin
        self.robot = robot
        self.data = robot.model.createData()
        self.geometry_data = pin.GeometryData(robot.collision_model)
        self.shapes: list[tuple[int, str, FloatArray]] = []
        parts = []
        for index, obj in enumerate(robot.collision_model.geometryObjects):
            g = obj.geometry
            if (obj.parentJoint > 0) != moving:
                continue
            if hasattr(g, "halfLength"):
                self.shapes.append((index, "capsule", np.array([g.radius, g.halfLength])))
                parts.append((np.zeros((meshes.CAPSULE_VERTICES, 3)), meshes.CAPSULE_FACES))
            elif hasattr(g, "halfSide"):
                self.shapes.append((index, "box", np.array(g.halfSide)))
                parts.append((np.zeros((meshes.BOX_VERTICES, 3)), meshes.BOX_FACES))
        self.faces = meshes.merge(parts)[1]

    def vertices(self, q: FloatArray) -> FloatArray:
        """Every vertex [m] at configuration ``q`` [rad]."""
        pin = self._pin
        model = self.robot.model
        pin.forwardKinematics(model, self.data, q)
        pin.updateGeometryPlacements(
            model, self.data, self.robot.collision_model, self.geometry_data
        )
        out = []
        for index, kind, dims in self.shapes:
            placement = self.geometry_data.oMg[index]
            r, t = placement.rotation, placement.translation
            if kind == "capsule":
                out.append(meshes.posed_capsule(r, t, float(dims[0]), float(dims[1])))
            else:
                out.append(meshes.box(r, t, dims))
        return np.vstack(out) if out else np.zeros((0, 3))


def _human_vertices(
    names: list[str], parts: dict[str, tuple[list[float], float]], hidden: FloatArray
) -> FloatArray:
    """Every part's capsule; a part not sensed collapses to the point ``hidden``."""
    out = []
    for name in names:
        if name in parts:
            c, radius = parts[name]
            out.append(meshes.capsule(np.array(c[:3]), np.array(c[3:]), radius))
        else:
            out.append(np.tile(hidden, (meshes.CAPSULE_VERTICES, 1)))
    return np.vstack(out) if out else np.zeros((0, 3))


def _scene_mesh(o: ObstacleRef) -> tuple[FloatArray, meshes.Faces] | None:
    rotation = meshes.quaternion_matrix(o.quaternion)
    t = np.array(o.translation)
    if o.kind == "box":
        return meshes.box(rotation, t, np.array(o.dims) / 2), meshes.BOX_FACES
    if o.kind == "sphere":
        return meshes.capsule(t, t, o.dims[0]), meshes.CAPSULE_FACES
    if o.kind == "capsule":
        return meshes.posed_capsule(rotation, t, o.dims[0], o.dims[1] / 2), meshes.CAPSULE_FACES
    return None  # cylinder: shown as a marker


def _mesh(vertices: FloatArray, faces: meshes.Faces | None = None, **style: Any) -> Any:
    import plotly.graph_objects as go

    v = vertices.astype(np.float32)
    topology = {} if faces is None else {"i": faces.i, "j": faces.j, "k": faces.k}
    return go.Mesh3d(x=v[:, 0], y=v[:, 1], z=v[:, 2], **topology, **style)


def replay_html(run: RunData, plan: Plan, robot: Any, out: Path) -> Path:
    """Write the replay of ``run`` (compiled from ``plan`` for ``robot``) to ``out``.

    Also writes ``plotly.min.js`` beside it unless it is there already.
    """
    import plotly.graph_objects as go
    from plotly.offline import get_plotlyjs

    from paci_cli.io import atomic_write_text

    times = [float(v) for v in run.telemetry.get("time", [])]
    joints = [k for k in run.telemetry if k.startswith("q")]
    q_all = np.array([[float(v) for v in run.telemetry[j]] for j in joints]).T
    sensed = _sensed(run.path / "sensed.csv")
    names = list(dict.fromkeys(name for _, parts in sensed for name in parts))
    body = RobotMesh(robot, moving=True)
    base = RobotMesh(robot, moving=False)
    human_faces = meshes.merge(
        [(np.zeros((meshes.CAPSULE_VERTICES, 3)), meshes.CAPSULE_FACES)] * len(names)
    )[1]
    step = times[1] - times[0] if len(times) > 1 else 1.0
    indices = list(range(0, len(times), max(1, round(FRAME_STEP / max(step, 1e-9))))) or [0]
    hidden = np.zeros(3)

    def human_at(t: float) -> FloatArray:
        current: dict[str, tuple[list[float], float]] = {}
        for stamp, parts in sensed:
            if stamp > t + 1e-9:
                break
            current = parts
        return _human_vertices(names, current, hidden)

    lighting = {"ambient": 0.75, "diffuse": 0.35, "specular": 0.05}
    robot_style = {"color": ROBOT_COLOR, "flatshading": True, "name": "robot", "lighting": lighting}
    human_style = {
        "color": HUMAN_COLOR,
        "flatshading": True,
        "name": "operator",
        "lighting": lighting,
    }
    start_q = q_all[indices[0]] if len(q_all) else robot.home
    start_t = times[indices[0]] if times else 0.0
    traces = [
        _mesh(body.vertices(start_q), body.faces, showlegend=True, **robot_style),
        _mesh(human_at(start_t), human_faces, showlegend=bool(names), opacity=0.9, **human_style),
    ]
    if base.shapes:
        traces.append(_mesh(base.vertices(start_q), base.faces, showlegend=False, **robot_style))
    frames = [
        go.Frame(
            data=[_mesh(body.vertices(q_all[k])), _mesh(human_at(times[k]))],
            name=f"{times[k]:.2f}",
            traces=[0, 1],
        )
        for k in indices
        if len(q_all)
    ]
    for o in plan.scene:
        shape = _scene_mesh(o)
        if shape is not None:
            traces.append(_mesh(*shape, color="#bbbbbb", opacity=0.3, name=o.name, showlegend=True))
        else:
            x, y, z = o.translation
            marker = {"size": 6, "color": "#999999"}
            traces.append(
                go.Scatter3d(x=[x], y=[y], z=[z], mode="markers", marker=marker, name=o.name)
            )
    figure = go.Figure(data=traces, frames=frames)
    _layout(figure, run, frames)
    html = figure.to_html(include_plotlyjs="directory", full_html=True, div_id="replay")
    atomic_write_text(out, html)
    js = out.parent / PLOTLY_JS
    if not js.exists():
        atomic_write_text(js, get_plotlyjs())
    return out


def _layout(figure: Any, run: RunData, frames: list[Any]) -> None:
    play = {"frame": {"duration": int(FRAME_STEP * 1000), "redraw": True}, "fromcurrent": True}
    pause = {"frame": {"duration": 0, "redraw": False}, "mode": "immediate"}
    figure.update_layout(
        title=f"{run.name}: {run.summary['status']} in {run.summary['total_time']:.1f} s",
        scene={
            "aspectmode": "data",
            "xaxis_title": "x [m]",
            "yaxis_title": "y [m]",
            "zaxis_title": "z [m]",
        },
        legend={"x": 0.0, "y": 1.0, "bgcolor": "rgba(255,255,255,0.6)"},
        updatemenus=[
            {
                "type": "buttons",
                "showactive": False,
                "x": 0.0,
                "y": 0.0,
                "buttons": [
                    {"label": "play", "method": "animate", "args": [None, play]},
                    {"label": "pause", "method": "animate", "args": [[None], pause]},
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
