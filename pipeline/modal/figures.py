"""Figures of the modal analysis (matplotlib figures without ``pyplot``, drawn by Agg).

* :func:`campbell_figure` — Campbell diagram: tracked frequencies over input speed (colour by
  whirl: forward, backward, mixed, planar, none), mesh-frequency harmonic lines h·fe_m and
  the critical crossings (marker area ∝ ρ_j,m).
* :func:`mesh_ratio_figure` — bar chart of ρ_j,m per mode and mesh (docs/modes.md §2).
* :func:`mode_shape_figure` — 3-D mode shapes drawn from the node positions of the DoF table:
  undeformed shafts (grey), deformed centre lines (translations), torsion as spokes rotated
  by the spin rotation about each shaft's axis.

Each builder returns a ``matplotlib.figure.Figure`` (no ``pyplot``: it costs a process about
0.05 s more to import and keeps every figure until closed); :func:`save_figure` writes it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from pipeline.fem.assembly import SystemMatrices
from pipeline.fem.frames import local_frame
from pipeline.fem.model import DriveTrain
from pipeline.fem.static import mesh_frequency_per_rpm

from .campbell import Campbell, CriticalSpeed, driver_teeth_in_order
from .eigen import ModalBasis
from .indicators import ModeIndicators

WHIRL_COLOURS = {"forward": "tab:red", "backward": "tab:blue", "mixed": "k", "planar": "tab:olive",
                 "none": "0.35"}


def save_figure(fig: Figure, path) -> Path:
    """Write ``fig`` to ``path`` (format from the suffix, 130 dpi).

    The figures of this module are plain :class:`~matplotlib.figure.Figure` objects, not held
    by ``pyplot``: nothing to close, the figure is freed with its last reference."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130, bbox_inches="tight")
    return path


def _track_whirl(whirl: np.ndarray) -> str:
    """Most frequent whirl class of a track (speeds > first if available)."""
    values = list(whirl[1:] if whirl.size > 1 else whirl)
    return max(set(values), key=values.count) if values else "mixed"


def campbell_figure(
    diagram: Campbell,
    model: DriveTrain,
    driver_teeth: Mapping[str, int] | Sequence[int],
    criticals: Sequence[CriticalSpeed] = (),
    harmonics: Sequence[int] = (1, 2, 3),
    frequency_max: float | None = None,
    title: str = "",
) -> Figure:
    """Campbell diagram (input speed [rpm] → frequency [Hz]).

    Parameters
    ----------
    diagram : :func:`pipeline.modal.campbell.campbell` result
    model : drive train (mesh drivers for the harmonic lines)
    driver_teeth : tooth counts of the driving gears (by mesh name or in mesh order)
    criticals : crossings to mark (marker area ∝ ρ)
    harmonics : harmonic lines h drawn per mesh
    frequency_max : upper frequency of the plot [Hz] (None: the highest track)
    """
    n = diagram.speeds_rpm
    fig = Figure(figsize=(9, 6))
    ax = fig.subplots()
    whirl = diagram.whirl
    for j in range(diagram.frequencies.shape[1]):
        ax.plot(n, diagram.frequencies[:, j], color=WHIRL_COLOURS[_track_whirl(whirl[:, j])],
                lw=1.2)
    per_rpm = mesh_frequency_per_rpm(model, diagram.ratios,
                                     driver_teeth_in_order(model, driver_teeth))
    fe = np.abs(n)[:, None] * per_rpm[None, :]
    styles = ["--", "-.", ":", (0, (5, 1, 1, 1))]
    for m, name in enumerate(diagram.mesh_names):
        for h in harmonics:
            ax.plot(n, h * fe[:, m], color=f"C{2 + m % 7}", ls=styles[(h - 1) % len(styles)],
                    lw=0.9, label=f"{h}×fe {name}")
    if criticals:
        rho = np.array([c.rho for c in criticals])
        ax.scatter([c.input_speed_rpm for c in criticals], [c.frequency_hz for c in criticals],
                   s=8.0 + 300.0 * rho, facecolors="none", edgecolors="k", lw=1.0, zorder=5,
                   label="critical (area ∝ ρ)")
    top = frequency_max if frequency_max is not None else float(np.nanmax(diagram.frequencies))
    ax.set_ylim(0.0, 1.05 * top)
    if n[-1] > n[0]:
        ax.set_xlim(n[0], n[-1])
    ax.set_xlabel("input speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    handles = [Line2D([], [], color=c, label=f"{k} whirl" if k in ("forward", "backward")
                      else k) for k, c in WHIRL_COLOURS.items()]
    ax.legend(handles=handles + ax.get_legend_handles_labels()[0], fontsize=7,
              loc="upper left", ncol=2)
    ax.set_title(title or f"Campbell diagram ({diagram.method} solution)")
    ax.grid(alpha=0.3)
    return fig


def mesh_ratio_figure(basis: ModalBasis, indicators: ModeIndicators,
                      frequency_max: float | None = None, title: str = "") -> Figure:
    """Bar chart of ρ_j,m [1] per mode (x: mode frequency [Hz]) and mesh."""
    keep = np.arange(basis.n_modes)
    if frequency_max is not None:
        keep = keep[basis.frequencies[keep] <= frequency_max]
    rho = indicators.mesh_ratio[keep]
    n_mesh = rho.shape[1]
    fig = Figure(figsize=(max(6.0, 0.28 * keep.size + 2.0), 4.5))
    ax = fig.subplots()
    width = 0.8 / max(n_mesh, 1)
    x = np.arange(keep.size)
    for m in range(n_mesh):
        ax.bar(x + (m - (n_mesh - 1) / 2) * width, rho[:, m], width,
               label=indicators.mesh_names[m], color=f"C{m}")
    ax.set_xticks(x)
    ax.set_xticklabels([f"{f:.0f}" for f in basis.frequencies[keep]], rotation=90, fontsize=7)
    ax.set_xlabel("mode frequency [Hz]")
    ax.set_ylabel("mesh strain-energy ratio ρ [1]")
    ax.set_ylim(0.0, max(1e-3, 1.1 * float(rho.max()) if rho.size else 1.0))
    ax.legend(fontsize=8)
    ax.set_title(title or "Mesh strain-energy ratio per mode")
    ax.grid(axis="y", alpha=0.3)
    return fig


def _node_data(matrices: SystemMatrices):
    d = matrices.dofs
    pos = np.asarray(d.position, float).reshape(-1, 6, 3)[:, 0]
    shaft = np.asarray(d.shaft).reshape(-1, 6)[:, 0]
    station = np.asarray(d.station, float).reshape(-1, 6)[:, 0]
    return pos, shaft, station


def mode_shape_figure(basis: ModalBasis, matrices: SystemMatrices, model: DriveTrain,
                      modes: Sequence[int], indicators: ModeIndicators | None = None,
                      amplitude: float = 0.15, spoke: float = 0.08) -> Figure:
    """3-D mode shapes of ``modes`` (indices in ``basis``), one panel each.

    Translations are scaled so the largest equals ``amplitude`` × the model size [1]; each
    node gets a spoke of length ``spoke`` × the model size, normal to its shaft, turned by 4 ×
    the node's spin rotation on the same scale (at most 0.6 rad for a purely torsional mode).
    """
    pos, shaft, station = _node_data(matrices)
    size = float(np.ptp(pos, axis=0).max()) or 1.0
    modes = list(modes)
    cols = min(3, max(1, len(modes)))
    rows = int(np.ceil(len(modes) / cols)) if modes else 1
    fig = Figure(figsize=(4.6 * cols, 4.2 * rows))
    for p, j in enumerate(modes):
        ax = fig.add_subplot(rows, cols, p + 1, projection="3d")
        phi = basis.shapes[:, j].reshape(-1, 6)
        tr = phi[:, :3]
        ro = phi[:, 3:]
        ref = max(np.abs(tr).max(), np.abs(ro).max() * size, 1e-300)
        scale = amplitude * size / ref
        for s in model.shafts:
            idx = np.flatnonzero(shaft == s.name)
            if idx.size == 0:
                continue
            idx = idx[np.argsort(station[idx])]
            p0 = pos[idx]
            p1 = p0 + scale * tr[idx]
            ax.plot(*p0.T, color="0.7", lw=1.0)
            ax.plot(*p1.T, color="C0", lw=1.8)
            r = local_frame(s.axis)
            spin = ro[idx] @ r[0]
            e1, e2 = r[1], r[2]
            ang = 4.0 * scale * spin / size
            tips = p1 + spoke * size * (np.outer(np.cos(ang), e1) + np.outer(np.sin(ang), e2))
            for a, b in zip(p1, tips, strict=True):
                ax.plot(*np.stack([a, b]).T, color="C3", lw=0.8)
        label = "" if indicators is None else f"\n{indicators.labels[j]}, ρ = " + ", ".join(
            f"{v:.3f}" for v in indicators.mesh_ratio[j])
        ax.set_title(f"mode {j}: {basis.frequencies[j]:.1f} Hz{label}", fontsize=8)
        ax.set_xlabel("X [m]", fontsize=7)
        ax.set_ylabel("Y [m]", fontsize=7)
        ax.set_zlabel("Z [m]", fontsize=7)
        ax.tick_params(labelsize=6)
        lo, hi = pos.min(axis=0) - 0.2 * size, pos.max(axis=0) + 0.2 * size
        mid, half = 0.5 * (lo + hi), 0.5 * float(np.max(hi - lo))
        ax.set_xlim(mid[0] - half, mid[0] + half)
        ax.set_ylim(mid[1] - half, mid[1] + half)
        ax.set_zlim(mid[2] - half, mid[2] + half)
    return fig
