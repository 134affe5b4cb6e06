"""Gear-dynamics figures of the spectra datasets (docs/report.md §5): the dynamic factor, the
dynamic mesh force and the dynamic transmission error of a mesh over speed per torque, and the
level differences of a case against a reference case.

The reductions are :mod:`pipeline.signal.dynamics_curves`; the noise floor is
:mod:`pipeline.signal.floor` (via :func:`pipeline.plots.spectra.above_floor_of`). Figures are
matplotlib ``Figure`` objects without pyplot, sized as :mod:`pipeline.plots.spectra`.
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib
import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from pipeline.plots.spectra import (
    STYLE,
    WIDTH,
    _component_index,
    _shade_unstable,
    _speed_index,
    _unit,
    above_floor_of,
)
from pipeline.signal.dynamics_curves import dynamic_factor, dynamic_rms, level_difference_db

__all__ = ["level_difference_figure", "mesh_curves", "mesh_dynamics_figure"]


def mesh_curves(spectra: xr.Dataset, mesh: str) -> dict[str, np.ndarray]:
    """Curves of ``mesh`` over the speeds of ``spectra``: ``speed`` [rpm], ``kv`` the dynamic
    factor K_v = max_t F(t)/W [1] and ``static`` W [N]
    (:func:`pipeline.signal.dynamics_curves.dynamic_factor`, over all speeds at once, or speed
    by speed when blocks of different lattices are joined into one sweep), ``force_rms`` the
    RMS of the dynamic mesh force [N] and ``dte_rms`` of the dynamic transmission error [m]
    (:func:`~pipeline.signal.dynamics_curves.dynamic_rms`, the 0 Hz mean left out); NaN at
    unstable speeds."""
    m = [str(v) for v in spectra["mesh"].values].index(mesh)
    freq = np.asarray(spectra["frequency"].transpose("speed", "line").values, float)
    fe = np.asarray(spectra["mesh_frequency"].transpose("speed", "mesh").values[:, 0], float)
    force = np.asarray(spectra["mesh_force"].transpose("speed", "mesh", "line").values)
    dte = np.asarray(spectra["dynamic_transmission_error"].transpose(
        "speed", "mesh", "line").values)
    try:                                  # one lattice over the speeds: one product
        got = dynamic_factor(freq, fe, force[:, m:m + 1])
        kv, static = got.factor[:, 0], got.static[:, 0]
    except ValueError:                    # blocks of other lattices joined: speed by speed
        kv = np.full(freq.shape[0], np.nan)
        static = np.full(freq.shape[0], np.nan)
        for s in range(freq.shape[0]):
            got = dynamic_factor(freq[s:s + 1], fe[s:s + 1], force[s:s + 1, m:m + 1])
            kv[s], static[s] = got.factor[0, 0], got.static[0, 0]
    return {"speed": np.asarray(spectra["speed"].values, float), "kv": kv, "static": static,
            "force_rms": dynamic_rms(force[:, m], freq), "dte_rms": dynamic_rms(dte[:, m], freq)}


def mesh_dynamics_figure(sets: Mapping[str, xr.Dataset], mesh: str) -> Figure:
    """Mesh ``mesh`` over speed, one curve per torque (``sets``: torque label [N·m] →
    spectra of the sweep): the dynamic factor K_v [1], the RMS of the dynamic mesh force [N]
    and of the dynamic transmission error [µm] (:func:`mesh_curves`); unstable speeds
    shaded."""
    with matplotlib.rc_context(STYLE):
        fig = Figure(figsize=(WIDTH, 6.6))
        axes = fig.subplots(3, 1, sharex=True)
        for i, (torque, ds) in enumerate(sets.items()):
            c = mesh_curves(ds, mesh)
            style = {"marker": "o", "ms": 3, "color": f"C{i}", "label": f"{torque} N·m"}
            axes[0].plot(c["speed"], c["kv"], **style)
            axes[1].plot(c["speed"], c["force_rms"], **style)
            axes[2].plot(c["speed"], 1e6 * c["dte_rms"], **style)
        first = next(iter(sets.values()))
        for ax, text in zip(axes, ("K_v = max F / W [1]", "dynamic mesh force RMS [N]",
                                   "dynamic TE RMS [µm]"), strict=True):
            _shade_unstable(ax, first)
            ax.set_ylabel(text)
            ax.grid(alpha=0.3)
        axes[0].legend(frameon=False, ncol=4)
        axes[-1].set_xlabel("input shaft speed [rpm]")
        fig.suptitle(f"Mesh {mesh}: dynamic factor, dynamic mesh force and DTE "
                     "(RMS: 0 Hz mean excluded)")
        fig.tight_layout()
        return fig


def level_difference_figure(
    sets: Mapping[str, xr.Dataset], reference: str, bearing: str, component: str,
    speed: float, *, noise_floor: float | None = None, n_lines: int = 8,
) -> Figure:
    """Level differences ΔL = 20 log10(|X| / |X_ref|) [dB] of every case of ``sets`` against
    the case ``reference`` (:func:`pipeline.signal.dynamics_curves.level_difference_db`) at
    ``bearing`` ``component``: top, the ``n_lines`` largest dynamic orders of the reference
    at ``speed`` [rpm] (lines matched by order label; a line below ``noise_floor`` in either
    case is absent: no bar, a cross at 0); bottom, the RMS of the dynamic part over speed
    (lines above the floor)."""
    if reference not in sets:
        raise KeyError(f"reference case {reference!r} is not among {list(sets)}")
    with matplotlib.rc_context(STYLE):
        fig = Figure(figsize=(WIDTH, 5.6))
        a_lines, a_rms = fig.subplots(2, 1)
        ref = sets[reference]
        c_ref = _component_index(ref, component)
        s_ref = _speed_index(ref, speed)
        lab_ref = [str(v) for v in ref["order_label"].values]
        data_ref = above_floor_of(ref, bearing, noise_floor)
        x_ref = ref["bearing_load"].sel(bearing=bearing).transpose(
            "speed", "component", "line").values
        mag = np.where(data_ref[s_ref, c_ref], np.nan_to_num(np.abs(x_ref[s_ref, c_ref])), 0.0)
        top = [j for j in np.argsort(-mag) if mag[j] > 0][:n_lines]
        others = [name for name in sets if name != reference]
        width = 0.8 / max(len(others), 1)
        rms_ref = dynamic_rms(x_ref[:, c_ref], ref["frequency"].values, data_ref[:, c_ref])
        for k, name in enumerate(others):
            ds = sets[name]
            c, s = _component_index(ds, component), _speed_index(ds, speed)
            lab = [str(v) for v in ds["order_label"].values]
            data = above_floor_of(ds, bearing, noise_floor)
            x = ds["bearing_load"].sel(bearing=bearing).transpose(
                "speed", "component", "line").values
            dl = []
            for j in top:
                if lab_ref[j] in lab:
                    i = lab.index(lab_ref[j])
                    dl.append(float(level_difference_db(x[s, c, i], x_ref[s_ref, c_ref, j],
                                                        data[s, c, i],
                                                        data_ref[s_ref, c_ref, j])))
                else:
                    dl.append(np.nan)
            xs = np.arange(len(top)) + (k - (len(others) - 1) / 2) * width
            a_lines.bar(xs, dl, width=width, color=f"C{k + 1}", label=name)
            absent = np.isnan(dl)
            a_lines.plot(xs[absent], np.zeros(absent.sum()), "x", color=f"C{k + 1}", ms=5)
            speeds = np.asarray(ref["speed"].values, float)
            idx = [_speed_index(ds, v) for v in speeds]
            rms = dynamic_rms(x[idx, c], ds["frequency"].values[idx], data[idx, c])
            a_rms.plot(speeds, level_difference_db(rms, rms_ref), marker="o", ms=3,
                       color=f"C{k + 1}", label=name)
        a_lines.axhline(0.0, color="k", lw=0.8)
        a_lines.set_xticks(np.arange(len(top)), [lab_ref[j] for j in top], fontsize=7)
        a_lines.set(xlabel="order (largest dynamic lines of the reference) [1]",
                    ylabel=f"ΔL {component} [dB re {reference}]",
                    title=f"Bearing {bearing} {component} at "
                          f"{float(ref['speed'].values[s_ref]):g} rpm against {reference}")
        a_rms.axhline(0.0, color="k", lw=0.8)
        _shade_unstable(a_rms, ref)
        a_rms.set(xlabel="input shaft speed [rpm]",
                  ylabel=f"ΔL dynamic RMS [dB re {reference}]",
                  title=f"RMS of the dynamic {component} ({_unit(component)}) against "
                        f"{reference}")
        for ax in (a_lines, a_rms):
            ax.grid(alpha=0.3)
            if others:
                ax.legend(frameon=False)
        fig.tight_layout()
        return fig
