"""Figure of an assembled drive train, drawn from a ``model`` stage result.

Shafts as lines through their nodes, gears as circles of their mesh radius in the plane
normal to the shaft axis, bearings as triangles (to ground) or squares (between shafts), mesh
points as stars with the mesh force direction, the housing frame axes at the origin. Three
views: isometric and two projections, so that an analyst sees the model they built.

The ``model_figure`` stage draws it (:mod:`pipeline.stages.model_figure`).
"""

from __future__ import annotations

import matplotlib
import numpy as np
import xarray as xr
from matplotlib.figure import Figure

COLOURS = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]


def _node_positions(ds: xr.Dataset) -> np.ndarray:
    pos = ds["dof_position"].values.reshape(-1, 6, 3)[:, 0, :]
    return pos


def _circle(centre, axis, radius, count=60):
    axis = axis / np.linalg.norm(axis)
    helper = np.eye(3)[np.argmin(np.abs(axis))]
    e1 = np.cross(axis, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    t = np.linspace(0, 2 * np.pi, count)
    return centre + radius * (np.outer(np.cos(t), e1) + np.outer(np.sin(t), e2))


def drivetrain_figure(ds: xr.Dataset, title: str = ""):
    """A matplotlib figure of the drive train of a model dataset (positions in mm)."""
    pos = _node_positions(ds) * 1e3
    node_shaft = ds["dof_shaft"].values.reshape(-1, 6)[:, 0]
    shafts = list(ds["shaft"].values)
    fig = Figure(figsize=(13, 5.2))
    views = [(fig.add_subplot(1, 3, 1, projection="3d"), None, "isometric"),
             (fig.add_subplot(1, 3, 2), (0, 1), "top view (X–Y)"),
             (fig.add_subplot(1, 3, 3), (0, 2), "side view (X–Z)")]

    def draw(ax, pts, plane, **kw):
        pts = np.atleast_2d(pts)
        if plane is None:
            return ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], **kw)
        return ax.plot(pts[:, plane[0]], pts[:, plane[1]], **kw)

    axes_of = {}
    for k, name in enumerate(shafts):
        idx = np.flatnonzero(node_shaft == name)
        pts = pos[idx]
        axis = pts[-1] - pts[0]
        axes_of[name] = axis / np.linalg.norm(axis)
        for ax, plane, _ in views:
            draw(ax, pts, plane, color=COLOURS[k % len(COLOURS)], lw=3, label=f"shaft {name}")
            draw(ax, pts, plane, color="k", ls="", marker=".", ms=3)
    mesh_nodes = ds["mesh_nodes"].values
    points = ds["mesh_point"].values * 1e3
    directions = ds["mesh_direction"].values
    for m in range(ds.sizes["mesh"]):
        for end in range(2):
            node = int(mesh_nodes[m, end])
            axis = axes_of[node_shaft[node]]
            arm = points[m] - pos[node]
            radius = np.linalg.norm(arm - (arm @ axis) * axis)
            ring = _circle(pos[node] + (arm @ axis) * axis, axis, radius)
            for ax, plane, _ in views:
                draw(ax, ring, plane, color="0.35", lw=1)
        arrow = np.vstack([points[m], points[m] + 40.0 * directions[m]
                           / np.linalg.norm(directions[m])])
        for ax, plane, _ in views:
            draw(ax, points[m], plane, color="crimson", marker="*", ms=12, ls="",
                 label="mesh point, force direction" if m == 0 else None)
            draw(ax, arrow, plane, color="crimson", lw=1.2)
    bearing_nodes = ds["bearing_nodes"].values
    for b, name in enumerate(ds["bearing"].values):
        node, other = (int(v) for v in bearing_nodes[b])
        marker = "^" if other < 0 else "s"
        for ax, plane, _ in views:
            draw(ax, pos[node], plane, color="tab:green", marker=marker, ms=9, ls="",
                 label="bearing" if b == 0 else None)
            if plane is not None:
                ax.annotate(str(name), pos[node][list(plane)], textcoords="offset points",
                            xytext=(4, 4), fontsize=8, color="tab:green")
            else:
                ax.text(*pos[node], f" {name}", fontsize=7, color="tab:green")
    span = np.ptp(pos, axis=0).max()
    for ax, plane, label in views:
        for i, (vec, axis_name) in enumerate(zip(np.eye(3), "XYZ", strict=True)):
            line = np.vstack([np.zeros(3), 0.12 * span * vec])
            draw(ax, line, plane, color="k", lw=1)
            tip = line[1] if plane is None else line[1][list(plane)]
            if plane is None:
                ax.text(*tip, axis_name, fontsize=9)
            elif i in plane:
                ax.annotate(axis_name, tip, fontsize=9)
        ax.set_title(label, fontsize=10)
        if plane is None:
            ax.set_xlabel("X [mm]")
            ax.set_ylabel("Y [mm]")
            ax.set_zlabel("Z [mm]")
            ax.set_box_aspect(np.maximum(np.ptp(pos, axis=0), 0.2 * span))
        else:
            ax.set_xlabel(f"{'XYZ'[plane[0]]} [mm]")
            ax.set_ylabel(f"{'XYZ'[plane[1]]} [mm]")
            ax.set_aspect("equal", adjustable="datalim")
            ax.grid(alpha=0.3)
    views[1][0].legend(fontsize=8, loc="best")
    fig.suptitle(title or "Drive-train model (housing frame)")
    fig.tight_layout()
    return fig
