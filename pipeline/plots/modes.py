"""Figures of the modes stage: Campbell diagram with mesh-harmonic lines and critical
crossings, and the mesh strain-energy ratio of each mode (from a ``modes`` stage result)."""

from __future__ import annotations

import matplotlib
import numpy as np
import xarray as xr
from matplotlib.figure import Figure

COLOURS = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]


def campbell_figure(ds: xr.Dataset, harmonics: int = 3, sweep: tuple[float, float] | None = None,
                    max_frequency: float | None = None, title: str = ""):
    """Campbell diagram: tracked natural frequencies [Hz] over input speed [rpm], the lines
    h·fe_m for h = 1…``harmonics``, and the critical crossings (marker area ∝ ρ)."""
    speeds = ds["speed"].values
    freq = ds["natural_frequency"].values
    top = max_frequency or (harmonics * float(ds["mesh_frequency_per_rpm"].max()) * speeds.max()
                            * 1.05)
    fig = Figure(figsize=(9, 6))
    ax = fig.subplots()
    rho = np.nanmax(ds["campbell_mesh_energy_ratio"].values, axis=(0, 2))  # per track
    for j in range(freq.shape[1]):
        if np.nanmin(freq[:, j]) > top:
            continue
        strong = rho[j] > 0.05
        ax.plot(speeds, freq[:, j], color="0.25" if strong else "0.7", lw=1.2 if strong else 0.6)
    for m, mesh in enumerate(ds["mesh"].values):
        for h in range(1, harmonics + 1):
            ax.plot(speeds, h * float(ds["mesh_frequency_per_rpm"][m]) * speeds,
                    color=COLOURS[m % len(COLOURS)], ls="--", lw=1,
                    label=f"{h}·fe ({mesh})" if h == 1 else None)
    if ds.sizes.get("critical", 0):
        r = ds["critical_mesh_energy_ratio"].values
        ax.scatter(ds["critical_speed"].values, ds["critical_frequency"].values,
                   s=20 + 600 * r / max(r.max(), 1e-12), facecolors="none", edgecolors="crimson",
                   label="critical crossing (size ∝ ρ)")
    if sweep is not None:
        ax.axvspan(*sweep, color="gold", alpha=0.15, label="speed sweep")
    ax.set(xlabel="input speed [rpm]", ylabel="frequency [Hz]", ylim=(0, top),
           xlim=(speeds.min(), speeds.max()), title=title or "Campbell diagram")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    return fig


def energy_ratio_figure(ds: xr.Dataset, max_frequency: float | None = None, title: str = ""):
    """Bar chart of the mesh strain-energy ratio ρ_j,m of each mode below ``max_frequency``."""
    f = ds["mean_natural_frequency"].values
    keep = np.flatnonzero(f <= (max_frequency or f.max()))
    rho = ds["mesh_energy_ratio"].values[:, keep]
    fig = Figure(figsize=(10, 3.8))
    ax = fig.subplots()
    width = 0.8 / rho.shape[0]
    for m, mesh in enumerate(ds["mesh"].values):
        ax.bar(np.arange(keep.size) + m * width, rho[m], width, label=str(mesh))
    ticks = np.arange(0, keep.size, max(1, keep.size // 25))
    ax.set_xticks(ticks + 0.4 - width / 2)
    ax.set_xticklabels([f"{f[keep][i]:.0f}" for i in ticks], rotation=60, fontsize=7)
    ax.set(xlabel="mode natural frequency [Hz]", ylabel="mesh energy ratio ρ [1]",
           title=title or "Mesh strain-energy ratio per mode")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    return fig
