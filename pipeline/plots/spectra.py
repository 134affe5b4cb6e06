"""Figures of the line spectra (datasets of :func:`pipeline.signal.line_spectra.compute_spectra`).

Magnitude and phase stems per bearing and component with order labels; reconstructed time
histories over one common period (the paper's figures 12–13 style); order tracks vs speed
with optional critical-speed markers; a colour map of line level over speed × frequency;
overlays of several cases on one axes; torque × speed maps. Unstable speeds (``stable`` = 0)
are never drawn as data: spectra and histories show an "UNSTABLE" notice, tracks and maps
shade or hatch them. Figures are sized for print (≈ 17 cm wide, 9 pt text).

Noise floor (docs/report.md §1): given ``noise_floor`` r, a figure leaves out every line below
r times the largest dynamic line of its bearing's force or moment vector at the same speed
(:func:`pipeline.signal.floor.bearing_load_above_floor`): such lines are not drawn (absent:
blank in tracks and maps), not labelled and not counted in RMS values. Critical speeds on the
order tracks are labelled with their mode and mesh order (:func:`critical_marks`).

The report draws them; :mod:`pipeline.stages.spectra_figure` draws them for one file.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib
import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from pipeline.signal.dynamics_curves import dynamic_rms
from pipeline.signal.floor import bearing_load_above_floor
from pipeline.signal.line_spectra import time_history
from pipeline.signal.lines import order_label

__all__ = [
    "CriticalMark",
    "above_floor_of",
    "campbell_map_figure",
    "critical_marks",
    "order_cuts_figure",
    "order_track_figure",
    "overlay_figure",
    "spectrum_figure",
    "time_history_figure",
    "time_history_overlay_figure",
    "torque_speed_map_figure",
]

STYLE = {"font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "legend.fontsize": 8,
         "xtick.labelsize": 8, "ytick.labelsize": 8}
WIDTH = 6.7  # inch, ≈ 17 cm


def _unit(component: str) -> str:
    return "N·m" if component.startswith("M") else "N"


def _speed_index(spectra: xr.Dataset, speed: float) -> int:
    return int(np.argmin(np.abs(np.asarray(spectra["speed"].values, float) - speed)))


#: a critical speed on the order tracks: (speed [rpm], label "mode j label, h·fe_m")
CriticalMark = tuple[float, str]


def critical_marks(modes: xr.Dataset, meshes: Sequence[str],
                   speed_range: tuple[float, float] | None = None) -> list[CriticalMark]:
    """Every row of the modes file's critical-speed table (``critical_speed`` [rpm],
    ``critical_mode``, ``critical_label``, ``critical_mesh``, ``critical_harmonic``) within
    ``speed_range`` [rpm] (all when None) as (speed, "mode j label, h·fe_m"), the order in the
    notation of the order labels (:func:`pipeline.signal.lines.order_label`, fe_m of mesh m
    in the order of ``meshes``)."""
    if modes.sizes.get("critical", 0) == 0:
        return []
    out = []
    for i in range(modes.sizes["critical"]):
        speed = float(modes["critical_speed"].values[i])
        if speed_range is not None and not speed_range[0] <= speed <= speed_range[1]:
            continue
        orders = [0] * len(meshes)
        mesh = str(modes["critical_mesh"].values[i])
        if mesh in meshes:
            orders[list(meshes).index(mesh)] = int(modes["critical_harmonic"].values[i])
            order = order_label(orders)
        else:
            order = f"{int(modes['critical_harmonic'].values[i])}·fe({mesh})"
        out.append((speed, f"mode {int(modes['critical_mode'].values[i])} "
                           f"{modes['critical_label'].values[i]}, {order}"))
    return sorted(out)


def above_floor_of(spectra: xr.Dataset, bearing: str, noise_floor: float | None) -> np.ndarray:
    """Lines of ``bearing`` that are data: bool (speed, component, line) in the order of
    ``spectra["component"]`` — above the noise floor ``noise_floor`` of the bearing's force or
    moment vector at each speed (:func:`pipeline.signal.floor.bearing_load_above_floor`), or,
    when None, every finite non-zero dynamic line (no floor)."""
    loads = spectra["bearing_load"].sel(bearing=bearing).transpose(
        "speed", "component", "line").values
    dynamic = np.array([str(v) != "mean" for v in spectra["order_label"].values])
    comps = [str(c) for c in spectra["component"].values]
    return bearing_load_above_floor(loads, comps, dynamic, float(noise_floor or 0.0))


def _component_index(spectra: xr.Dataset, component: str) -> int:
    return [str(c) for c in spectra["component"].values].index(component)


def _floor_text(noise_floor: float | None) -> str:
    return "" if noise_floor is None else f"; lines below {noise_floor:g} of the bearing's " \
        "largest dynamic line left out"


def _unstable_note(ax, speed: float) -> None:
    ax.text(0.5, 0.5, f"UNSTABLE at {speed:g} rpm\n(parametric instability: no valid "
            "steady-state spectrum)", transform=ax.transAxes, ha="center", va="center",
            color="firebrick", fontsize=10, fontweight="bold")


def _shade_unstable(ax, spectra: xr.Dataset) -> None:
    sp = np.asarray(spectra["speed"].values, float)
    bad = ~np.asarray(spectra["stable"].values).astype(bool)
    if sp.size < 2:
        return
    half = np.diff(sp).min() / 2 if sp.size > 1 else 1.0
    labelled = False
    for v in sp[bad]:
        ax.axvspan(v - half, v + half, color="firebrick", alpha=0.15, lw=0,
                   label=None if labelled else "unstable (no valid spectrum)")
        labelled = True


def spectrum_figure(
    spectra: xr.Dataset, speed: float, bearing: str, *,
    components: Sequence[str] | None = None, n_labels: int = 5, dynamic_range: float = 80.0,
    noise_floor: float | None = None,
) -> Figure:
    """Magnitude (stems, log scale) and phase of each component of ``bearing`` at ``speed``
    [rpm]; the ``n_labels`` largest dynamic lines carry their order labels. Lines more than
    ``dynamic_range`` dB below the largest dynamic line of the component are not drawn, nor
    lines below ``noise_floor`` (module docstring)."""
    with matplotlib.rc_context(STYLE):
        comps = list(components or [str(c) for c in spectra["component"].values])
        s = _speed_index(spectra, speed)
        sp = spectra.isel(speed=s).sel(bearing=bearing)
        fig = Figure(figsize=(WIDTH, 1.6 * len(comps) + 0.6))
        axes = fig.subplots(len(comps), 2, sharex=True, squeeze=False)
        f = sp["frequency"].values
        labels = [str(v) for v in sp["order_label"].values]
        data = above_floor_of(spectra, bearing, noise_floor)[s] if noise_floor is not None \
            else None
        for row, comp in zip(axes, comps, strict=True):
            a_m, a_p = row
            mag = sp["bearing_load_magnitude"].sel(component=comp).values
            ph = sp["bearing_load_phase"].sel(component=comp).values
            a_m.set_ylabel(f"|{comp}| [{_unit(comp)}]")
            a_p.set_ylabel(f"∠{comp} [deg]")
            if not bool(sp["stable"]):
                _unstable_note(a_m, float(sp["speed"]))
                continue
            dynamic = np.where(np.array(labels) != "mean", np.nan_to_num(mag), 0.0)
            floor = dynamic.max() * 10.0 ** (-dynamic_range / 20.0)
            shown = (mag > floor) & (mag > 0)
            if data is not None:
                shown &= data[_component_index(spectra, comp)]
            if not shown.any():
                a_m.text(0.5, 0.5, "no load: this bearing carries no such component",
                         ha="center", va="center", transform=a_m.transAxes, fontsize=8)
                continue
            a_m.stem(f[shown], mag[shown], basefmt=" ")
            a_m.set_yscale("log")
            a_m.set_ylim(floor, None)
            a_p.stem(f[shown], ph[shown], basefmt=" ")
            a_p.set_ylim(-180, 180)
            a_p.set_yticks([-180, -90, 0, 90, 180])
            dyn = [i for i in np.argsort(-np.nan_to_num(mag)) if labels[i] != "mean"
                   and shown[i]]
            for rank, i in enumerate(dyn[:n_labels]):
                a_m.annotate(labels[i], (f[i], mag[i]), textcoords="offset points",
                             xytext=(6, 2 - 9 * (rank % 2)), ha="left", fontsize=7)
        for a in axes[-1]:
            a.set_xlabel("frequency [Hz]")
        fig.suptitle(f"Bearing {bearing}: load line spectrum at {float(sp['speed']):g} rpm "
                     "(peak amplitudes, phase at t = 0)")
        fig.tight_layout()
        return fig


def time_history_figure(
    spectra: xr.Dataset, speed: float, *, bearings: Sequence[str] | None = None,
    components: Sequence[str] = ("Fx", "Fy", "Fz"),
) -> Figure:
    """Reconstructed load histories over the common period at ``speed`` [rpm] (stored, or
    synthesized from the lines: :func:`pipeline.signal.line_spectra.time_history`), one
    panel per bearing, with RMS and peak-to-peak in the legend (the paper's figures 12–13)."""
    with matplotlib.rc_context(STYLE):
        s = _speed_index(spectra, speed)
        sp = spectra.isel(speed=s)
        names = list(bearings or [str(b) for b in sp["bearing"].values])
        fig = Figure(figsize=(WIDTH, 1.9 * len(names) + 0.6))
        axes = fig.subplots(len(names), 1, sharex=True, squeeze=False)
        t, hist = time_history(spectra, speed)
        t_ms = t * 1e3
        for ax, b in zip(axes[:, 0], names, strict=True):
            ax.set_ylabel(f"{b} load [{_unit(components[0])}]")
            if not bool(sp["stable"]):
                _unstable_note(ax, float(sp["speed"]))
                continue
            for comp in components:
                y = hist.sel(bearing=b, component=comp).values
                rms = float(sp["bearing_load_rms"].sel(bearing=b, component=comp))
                p2p = float(sp["bearing_load_peak_to_peak"].sel(bearing=b, component=comp))
                ax.plot(t_ms, y, lw=1.0, label=f"{comp}: RMS {rms:.4g}, p-p {p2p:.4g} "
                        f"{_unit(comp)}")
            ax.legend(loc="upper right", ncol=1, frameon=False)
            ax.grid(alpha=0.3)
        exact = bool(sp["period_is_exact"])
        axes[-1, 0].set_xlabel("time [ms]" + ("" if exact else
                                              " (long window: lines not commensurate)"))
        kind = "one common period" if exact else "long window"
        fig.suptitle(f"Bearing loads over {kind} ({float(sp['period']) * 1e3:.4g} ms) at "
                     f"{float(sp['speed']):g} rpm")
        fig.tight_layout()
        return fig


def time_history_overlay_figure(
    sets: Mapping[str, xr.Dataset], speed: float, bearing: str, component: str,
) -> Figure:
    """Several cases (e.g. "optimal" and "realistic" gears) on one axes: the reconstructed
    ``component`` load history of ``bearing`` at ``speed`` [rpm] over the common period —
    the paper's figures 12–13 (dynamic load on bearing B5, cases 1 & 2)."""
    with matplotlib.rc_context(STYLE):
        fig = Figure(figsize=(WIDTH, 3.2))
        ax = fig.subplots()
        for i, (name, ds) in enumerate(sets.items()):
            sp = ds.isel(speed=_speed_index(ds, speed))
            if not bool(sp["stable"]):
                ax.plot([], [], " ", label=f"{name}: UNSTABLE at {float(sp['speed']):g} rpm "
                        "(no valid history)")
                continue
            t, hist = time_history(ds, speed)
            y = hist.sel(bearing=bearing, component=component).values
            p2p = float(sp["bearing_load_peak_to_peak"].sel(bearing=bearing,
                                                            component=component))
            ax.plot(t * 1e3, y, lw=1.1, color=f"C{i}",
                    label=f"{name} (p-p {p2p:.4g} {_unit(component)})")
        ax.set(xlabel="time [ms]", ylabel=f"{component} on {bearing} [{_unit(component)}]",
               title=f"Dynamic load {component} on bearing {bearing} at {speed:g} rpm")
        ax.grid(alpha=0.3)
        ax.legend(frameon=False)
        fig.tight_layout()
        return fig


def _draw_tracks(ax, spectra: xr.Dataset, bearing: str, component: str,
                 labels: Sequence[str] | None, criticals: Sequence[CriticalMark], level: bool,
                 n_tracks: int, noise_floor: float | None) -> None:
    """Order tracks of one component on ``ax`` (see :func:`order_track_figure`)."""
    q = "level" if level else "magnitude"
    var = spectra[f"bearing_load_{q}"].sel(bearing=bearing, component=component).values
    lab = [str(v) for v in spectra["order_label"].values]
    data = above_floor_of(spectra, bearing, noise_floor)[:, _component_index(spectra, component)]
    if labels is None:
        mag = spectra["bearing_load_magnitude"].sel(bearing=bearing, component=component).values
        peak = np.max(np.where(data, np.nan_to_num(mag), -np.inf), axis=0)
        labels = [lab[i] for i in np.argsort(-peak) if lab[i] != "mean"
                  and np.isfinite(peak[i])][:n_tracks]
    sp = spectra["speed"].values
    for name in labels:
        j = lab.index(name)
        ax.plot(sp, np.where(data[:, j], var[:, j], np.nan), marker="o", ms=3, label=name)
    if not labels:
        ax.text(0.5, 0.5, "no line above the noise floor", ha="center", va="center",
                transform=ax.transAxes, fontsize=8)
    _shade_unstable(ax, spectra)
    for i, (v, text) in enumerate(criticals):
        ax.axvline(v, color="k", ls="--", lw=0.8, label="critical speed" if i == 0 else None)
        if text:
            ax.annotate(text, (v, 1.0), xycoords=("data", "axes fraction"), rotation=90,
                        ha="right", va="top", fontsize=6, xytext=(-1, -2),
                        textcoords="offset points")
    unit = f"dB re 1 {_unit(component)} RMS" if level else _unit(component)
    ax.set(xlabel="input shaft speed [rpm]", ylabel=f"{component} [{unit}]")
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(ncol=3, frameon=False, fontsize=7)


def _marks(critical_speeds: Sequence[float],
           criticals: Sequence[CriticalMark]) -> list[CriticalMark]:
    return [*((float(v), "") for v in critical_speeds), *criticals]


def order_track_figure(
    spectra: xr.Dataset, bearing: str, component: str, *,
    labels: Sequence[str] | None = None, critical_speeds: Sequence[float] = (),
    level: bool = True, n_tracks: int = 6, criticals: Sequence[CriticalMark] = (),
    noise_floor: float | None = None,
) -> Figure:
    """Level [dB] (or magnitude) of order labels vs speed; unstable speeds shaded; vertical
    dashed lines at ``critical_speeds`` [rpm] (unlabelled) and at ``criticals`` (speed [rpm],
    label; :func:`critical_marks`), labelled. Default labels: the ``n_tracks`` largest dynamic
    orders above ``noise_floor``; points below it are left blank (module docstring)."""
    with matplotlib.rc_context(STYLE):
        fig = Figure(figsize=(WIDTH, 3.4))
        ax = fig.subplots()
        _draw_tracks(ax, spectra, bearing, component, labels,
                     _marks(critical_speeds, criticals), level, n_tracks, noise_floor)
        ax.set_title(f"Order tracks, bearing {bearing} {component}")
        fig.tight_layout()
        return fig


def order_cuts_figure(
    spectra: xr.Dataset, bearing: str, components: Sequence[str], *,
    criticals: Sequence[CriticalMark] = (), n_tracks: int = 5,
    noise_floor: float | None = None,
) -> Figure:
    """Order cuts of ``bearing``: one panel per component of ``components``, the level
    [dB re 1 N or 1 N·m RMS] of its ``n_tracks`` largest orders above ``noise_floor`` over
    speed, with every critical speed of ``criticals`` dashed and labelled with its mode and
    mesh order (:func:`critical_marks`); unstable speeds shaded."""
    with matplotlib.rc_context(STYLE):
        comps = list(components)
        fig = Figure(figsize=(WIDTH, 2.6 * len(comps) + 0.5))
        axes = fig.subplots(len(comps), 1, sharex=True, squeeze=False)[:, 0]
        for ax, comp in zip(axes, comps, strict=True):
            _draw_tracks(ax, spectra, bearing, comp, None, criticals, True, n_tracks,
                         noise_floor)
        fig.suptitle(f"Order cuts, bearing {bearing}{_floor_text(noise_floor)}")
        fig.tight_layout()
        return fig


def campbell_map_figure(spectra: xr.Dataset, bearing: str, component: str, *,
                        dynamic_range: float = 60.0, noise_floor: float | None = None,
                        title: str = "Line levels") -> Figure:
    """Line level [dB re 1 N or 1 N·m RMS] as colour over speed [rpm] × frequency [Hz]: the
    waterfall of the bearing's lines (the mean line left out, and the lines below
    ``noise_floor``: module docstring; unstable speeds marked)."""
    with matplotlib.rc_context(STYLE):
        lvl = spectra["bearing_load_level"].sel(bearing=bearing, component=component).values
        f = spectra["frequency"].values
        sp = np.broadcast_to(spectra["speed"].values[:, None], f.shape)
        ok = (f > 0) & np.isfinite(lvl)
        if noise_floor is not None:
            ok &= above_floor_of(spectra, bearing, noise_floor)[
                :, _component_index(spectra, component)]
        fig = Figure(figsize=(WIDTH, 4.0))
        ax = fig.subplots()
        vmax = float(np.max(lvl[ok])) if ok.any() else 0.0
        sc = ax.scatter(sp[ok], f[ok], c=lvl[ok], s=14, cmap="viridis",
                        vmin=vmax - dynamic_range, vmax=vmax)
        bar = fig.colorbar(sc, ax=ax)
        bar.set_label(f"level [dB re 1 {_unit(component)} RMS]")
        bad = ~np.asarray(spectra["stable"].values).astype(bool)
        if bad.any():
            ax.scatter(spectra["speed"].values[bad], np.zeros(bad.sum()), marker="x",
                       color="firebrick", label="unstable (no valid spectrum)")
            ax.legend(frameon=False)
        ax.set(xlabel="input shaft speed [rpm]", ylabel="frequency [Hz]",
               title=f"{title}, bearing {bearing} {component}")
        fig.tight_layout()
        return fig


def overlay_figure(
    sets: Mapping[str, xr.Dataset], bearing: str, component: str, *,
    speed: float | None = None, label: str | None = None,
    critical_speeds: Sequence[float] = (), n_labels: int = 4, noise_floor: float | None = None,
) -> Figure:
    """Several cases on one axes: the line spectra at ``speed`` [rpm] (markers, log scale),
    with the ``n_labels`` largest lines of each case labelled (the paper's figures 15–17), or,
    when ``speed`` is None, the track of order ``label`` vs speed [dB]. Lines below
    ``noise_floor`` (of each case's own bearing vector) are left out (module docstring)."""
    with matplotlib.rc_context(STYLE):
        fig = Figure(figsize=(WIDTH, 3.4))
        ax = fig.subplots()
        markers = "osd^v<>p"
        for i, (name, ds) in enumerate(sets.items()):
            if speed is not None:
                s = _speed_index(ds, speed)
                sp = ds.isel(speed=s)
                if not bool(sp["stable"]):
                    ax.plot([], [], " ", label=f"{name}: UNSTABLE at {float(sp['speed']):g} rpm")
                    continue
                mag = sp["bearing_load_magnitude"].sel(bearing=bearing, component=component)
                if noise_floor is not None:
                    data = above_floor_of(ds, bearing, noise_floor)[
                        s, _component_index(ds, component)]
                    mag = mag.where(data)
                fr = sp["frequency"].values
                # side-by-side stems: offset of 0.5 % of the band per case (display only)
                fx = fr + 0.005 * np.nanmax(fr) * (i - (len(sets) - 1) / 2)
                ax.vlines(fx, 0, mag.values, colors=f"C{i}", lw=0.8)
                ax.plot(fx, mag.values, markers[i % 8], color=f"C{i}", ms=4, label=name,
                        ls="none")
                labels = [str(v) for v in sp["order_label"].values]
                top = [j for j in np.argsort(-np.nan_to_num(mag.values))
                       if labels[j] != "mean" and np.nan_to_num(mag.values[j]) > 0][:n_labels]
                for j in top:
                    ax.annotate(labels[j], (fx[j], mag.values[j]),
                                textcoords="offset points", xytext=(0, 3), ha="center",
                                fontsize=7, color=f"C{i}")
            else:
                lab = [str(v) for v in ds["order_label"].values]
                var = ds["bearing_load_level"].sel(bearing=bearing, component=component)
                track = var.values[:, lab.index(label)]
                if noise_floor is not None:
                    track = np.where(above_floor_of(ds, bearing, noise_floor)[
                        :, _component_index(ds, component), lab.index(label)], track, np.nan)
                ax.plot(ds["speed"].values, track,
                        marker=markers[i % 8], ms=3, color=f"C{i}", label=name)
                bad = ~np.asarray(ds["stable"].values).astype(bool)
                ax.plot(ds["speed"].values[bad], np.full(bad.sum(), np.nan))
        if speed is not None:
            ax.set_yscale("log")
            ax.set(xlabel="frequency [Hz]", ylabel=f"|{component}| [{_unit(component)}]",
                   title=f"Bearing {bearing} {component} at {speed:g} rpm")
        else:
            for j, v in enumerate(critical_speeds):
                ax.axvline(v, color="k", ls="--", lw=0.8,
                           label="critical speed" if j == 0 else None)
            ax.set(xlabel="input shaft speed [rpm]",
                   ylabel=f"{component} [dB re 1 {_unit(component)} RMS]",
                   title=f"Order {label}, bearing {bearing} {component}")
        ax.grid(alpha=0.3)
        ax.legend(frameon=False)
        fig.tight_layout()
        return fig


def torque_speed_map_figure(
    sets: Mapping[float, xr.Dataset], bearing: str, component: str, *,
    label: str | None = None, noise_floor: float | None = None,
) -> Figure:
    """Map over torque [N·m] × speed [rpm] of the level of order ``label`` [dB], or, when
    ``label`` is None, of the RMS of the dynamic part of the load, 20 log10(x_dyn,RMS / 1 N)
    (:func:`pipeline.signal.dynamics_curves.dynamic_rms`: the 0 Hz mean, the static load, left
    out, and the lines below ``noise_floor``); unstable points hatched (left blank)."""
    with matplotlib.rc_context(STYLE):
        torques = sorted(sets)
        speeds = np.asarray(sets[torques[0]]["speed"].values, float)
        Z = np.full((len(torques), speeds.size), np.nan)
        for i, tq in enumerate(torques):
            ds = sets[tq]
            for j, v in enumerate(speeds):
                s = _speed_index(ds, v)
                if not bool(ds["stable"].values[s]):
                    continue
                if label is None:
                    c = _component_index(ds, component)
                    lines = ds["bearing_load"].sel(bearing=bearing).transpose(
                        "speed", "component", "line").values[s, c]
                    rms = float(dynamic_rms(lines, ds["frequency"].values[s],
                                            above_floor_of(ds, bearing, noise_floor)[s, c]))
                    Z[i, j] = 20 * np.log10(rms) if rms > 0 else np.nan
                else:
                    lab = [str(x) for x in ds["order_label"].values]
                    Z[i, j] = float(ds["bearing_load_level"].sel(
                        bearing=bearing, component=component).values[s, lab.index(label)])
        fig = Figure(figsize=(WIDTH, 3.6))
        ax = fig.subplots()
        ax.set_facecolor("0.85")
        mesh = ax.pcolormesh(speeds, np.asarray(torques, float), Z, shading="nearest",
                             cmap="magma")
        bar = fig.colorbar(mesh, ax=ax)
        what = "RMS of the dynamic load" if label is None else f"order {label}"
        bar.set_label(f"{what} [dB re 1 {_unit(component)} RMS]")
        ax.set(xlabel="input shaft speed [rpm]", ylabel="input torque [N·m]",
               title=f"{what}, bearing {bearing} {component} (grey: unstable, no spectrum)")
        fig.tight_layout()
        return fig
