"""Line spectra of a response file: merged lines, levels, order labels, time histories.

Input (one case, torque and speed block, docs/conventions.md §5): coordinates ``speed`` [rpm],
``line``, ``mesh``, ``bearing``, ``component`` (Fx Fy Fz Mx My Mz, housing frame); variables
``frequency`` (speed, line) [Hz], ``mesh_order`` (line, mesh) [1], optionally
``shaft_order`` (line, shaft) [1] (sidebands), ``mesh_frequency`` (speed, mesh) [Hz],
the complex one-sided peak amplitudes ``bearing_load`` (speed, bearing, component, line)
[N or N*m], ``dynamic_transmission_error`` (speed, mesh, line) [m], ``mesh_force``
(speed, mesh, line) [N], ``bearing_position`` (bearing, xyz) [m] and ``stable`` (speed)
int8.

Signal, coincident lines, magnitude, phase, level, order labels and the common period follow
the conventions of :mod:`pipeline.signal.lines`, whose functions build the spectra here; the
``spectra`` stage (:mod:`pipeline.stages.spectra`) writes :func:`compute_spectra` of its response
file.

- **Unstable speeds** (``stable`` = 0, parametric instability): no steady-state spectrum
  exists. Every derived variable (magnitudes, levels, phases, time histories, RMS, peak-to-
  peak, dominant lines) is NaN / −1 there, the complex merged amplitudes too, and ``stable``
  is carried through; the dataset attribute ``unstable_speeds_rpm`` lists them.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from pipeline import registry
from pipeline.signal.lines import (
    choose_window,
    dominant_lines,
    group_coincident_lines,
    level_db,
    line_rms,
    magnitude,
    merge_groups,
    order_label,
    phase_deg,
    representative_orders,
    synthesize,
)

__all__ = [
    "CARRIED",
    "SIGNALS",
    "SPEED_MATCH_RPM",
    "as_spectra",
    "bearing_positions",
    "compute_spectra",
    "derived_names",
    "dominant_lines_table",
    "format_dominant_table",
    "order_tracks",
    "select_speeds",
    "speed_index",
    "stored_spectra",
    "time_history",
    "with_derived",
]

#: complex line variables of the response stage: (units, level reference or None, what)
SIGNALS = registry.SIGNALS

#: per-speed checks of the response stage carried unchanged into the spectra file (the
#: report reads them there): contact-loss margin and flags, parametric stability margin
CARRIED = ("minimum_mesh_force", "contact_margin", "contact_loss", "stability_margin")

#: a listed speed [rpm] (``spectra.time_histories_rpm``, ``export.speeds_rpm``) selects the
#: computed speeds within this distance of it: half the 0.01 rpm of the speed labels
#: (:func:`pipeline.canonical.speed_label`), so the label of a speed selects it
SPEED_MATCH_RPM = 0.005


def select_speeds(speeds: Sequence[float] | np.ndarray, selection) -> np.ndarray:
    """Indices (increasing) of the ``speeds`` [rpm] a selection picks: ``"all"`` every
    speed; a list of rpm (or one rpm) the speeds within :data:`SPEED_MATCH_RPM` of a listed
    value (listed speeds outside ``speeds`` pick nothing: they may belong to another speed
    block)."""
    sp = np.asarray(speeds, float).reshape(-1)
    if isinstance(selection, str):
        if selection != "all":
            raise ValueError(f"speed selection {selection!r}: a list of rpm or 'all'")
        return np.arange(sp.size)
    wanted = np.atleast_1d(np.asarray(selection, float)).reshape(-1)
    if wanted.size == 0:
        return np.zeros(0, int)
    hit = np.any(np.abs(sp[:, None] - wanted[None, :]) <= SPEED_MATCH_RPM + 1e-12 * sp[:, None],
                 axis=1)
    return np.flatnonzero(hit)


def _masked(values: np.ndarray, stable: np.ndarray, fill=np.nan) -> np.ndarray:
    """Set the entries of unstable speeds (first axis) to ``fill``."""
    out = np.array(values, copy=True)
    out[~stable] = fill
    return out


def _a(name: str, **extra) -> dict[str, str]:
    """Registered attributes of ``name`` (:mod:`pipeline.registry`) and ``extra``."""
    return {**registry.attrs(name), **extra}


def compute_spectra(
    response: xr.Dataset,
    *,
    rtol: float = 1e-9,
    n_dominant: int = 5,
    samples_per_cycle: int = 16,
    max_samples: int = 4096,
    include_mean_in_dominant: bool = False,
    time_histories_rpm: Sequence[float] | str = "all",
) -> xr.Dataset:
    """Spectra of one response block (see the module docstring for every convention).

    Parameters
    ----------
    response : response-stage dataset (docs/conventions.md §5)
    rtol : relative tolerance of coincident line frequencies and of commensurability
    n_dominant : number of dominant lines per bearing/component (and per mesh)
    samples_per_cycle, max_samples : sampling of the reconstructed time histories
    include_mean_in_dominant : rank the 0 Hz line among the dominant lines (default no)
    time_histories_rpm : speeds [rpm] whose time histories are stored (:func:`select_speeds`:
        a list or ``"all"``); every other history is :func:`time_history` of the lines
        (the same synthesis, so the same numbers), and the peak-to-peak values are those
        of every speed's history either way

    Returns
    -------
    xarray.Dataset with coordinates ``speed``, ``line`` (merged), ``order_label`` (line),
    ``mesh``, ``bearing``, ``component``, ``rank`` and, when histories are stored,
    ``history_speed`` and ``cycle_fraction``; variables ``frequency``, ``mesh_order``,
    ``mesh_frequency``, ``line_multiplicity``, ``order_aliases``, ``stable``,
    ``base_frequency``, ``period``, ``period_is_exact``, ``time`` (history_speed,
    cycle_fraction), ``bearing_position`` and, for each signal S of :data:`SIGNALS`
    present, ``S`` (merged complex), ``S_magnitude``, ``S_phase``, ``S_level`` (loads only;
    these three :func:`with_derived` of ``S``, left out of the file by
    :func:`stored_spectra`), ``S_time`` (history_speed, ..., cycle_fraction), ``S_rms``,
    ``S_peak_to_peak``, ``S_dominant_line``, ``S_dominant_magnitude``,
    ``S_dominant_frequency``. The attribute ``history_samples`` is the number of samples of
    every history.
    """
    freq = np.asarray(response["frequency"].transpose("speed", "line").values, float)
    stable = np.asarray(response["stable"].values).astype(bool).reshape(-1)
    n_speed = freq.shape[0]
    meshes = [str(m) for m in response["mesh"].values]
    valid = np.all(np.isfinite(freq), axis=1)
    if not valid.any():
        raise ValueError("no speed with finite line frequencies")
    groups = group_coincident_lines(freq[valid], rtol=rtol)
    n_line = len(groups)
    orders_in = np.asarray(response["mesh_order"].transpose("line", "mesh").values)
    orders_in = np.rint(orders_in).astype(int)
    nm = orders_in.shape[1]
    shafts: list[str] = []
    if "shaft_order" in response:
        so = np.rint(response["shaft_order"].transpose("line", "shaft").values).astype(int)
        used = np.any(so != 0, axis=0)        # shafts carrying sideband orders
        shafts = [str(v) for v in np.asarray(response["shaft"].values)[used]]
        orders_in = np.concatenate([orders_in, so[:, used]], axis=1)
    rep_all = np.array([representative_orders(orders_in[mem])
                        for mem in groups]).reshape(n_line, -1)
    rep = rep_all[:, :nm]

    def label_of(o):                          # mesh + shaft orders → label
        return order_label(o[:nm], o[nm:], shafts)

    mf = np.stack([freq[:, mem].mean(axis=1) for mem in groups], axis=1)
    fmax = freq[valid].max(axis=1, keepdims=True)
    is_mean = np.all(mf[valid] <= rtol * fmax, axis=0)
    mf[:, is_mean] = 0.0
    labels = ["mean" if is_mean[i] else label_of(rep_all[i]) for i in range(n_line)]
    aliases = []
    for i, mem in enumerate(groups):
        first = "mean" if is_mean[i] else label_of(rep_all[i])
        names = list(dict.fromkeys([first] + [label_of(o) for o in orders_in[mem]]))
        aliases.append(" = ".join(names))
    if len(set(labels)) != len(labels):
        raise ValueError("two merged lines have the same order label; check mesh_order")

    fe = np.asarray(response["mesh_frequency"].transpose("speed", "mesh").values, float)
    windows = [choose_window(mf[s], fe[s, 0], rtol=rtol, samples_per_cycle=samples_per_cycle,
                             max_samples=max_samples) if valid[s] else (np.nan, 1, False)
               for s in range(n_speed)]
    n_samp = max(w[1] for w in windows)
    frac = np.arange(n_samp) / n_samp
    period = np.array([w[0] for w in windows])
    exact = np.array([w[2] for w in windows], dtype=np.int8)
    f0 = np.where(exact.astype(bool), 1.0 / period, np.nan)
    time = period[:, None] * frac[None, :]
    kept = select_speeds(response["speed"].values, time_histories_rpm)

    coords = {
        "speed": ("speed", response["speed"].values, _a("speed")),
        "line": ("line", np.arange(n_line), _a("line")),
        "order_label": ("line", np.array(labels, dtype=object),
                        _a("order_label")),
        "mesh": ("mesh", np.array(meshes, dtype=object), _a("mesh")),
        "rank": ("rank", np.arange(n_dominant), _a("rank")),
    }
    if kept.size:
        coords["history_speed"] = ("history_speed", response["speed"].values[kept],
                                   _a("history_speed"))
        coords["cycle_fraction"] = ("cycle_fraction", frac, _a("cycle_fraction"))
    if shafts:      # sidebands: shaft orders of the representative lattice point
        coords["sideband_shaft"] = ("sideband_shaft", np.array(shafts, dtype=object),
                                    _a("sideband_shaft"))
    for name in ("bearing", "component"):
        if name in response.coords:
            coords[name] = (name, np.array([str(v) for v in response[name].values],
                                           dtype=object),
                            _a(name))
    data: dict[str, tuple] = {
        "frequency": (("speed", "line"), mf, _a("frequency")),
        "mesh_order": (("line", "mesh"), rep,
                       _a("mesh_order")),
        "mesh_frequency": (("speed", "mesh"), fe, _a("mesh_frequency")),
        **({"shaft_order": (("line", "sideband_shaft"), rep_all[:, nm:],
                            _a("shaft_order"))}
           if shafts else {}),
        "line_multiplicity": (("line",), np.array([m.size for m in groups]),
                              _a("line_multiplicity")),
        "order_aliases": (("line",), np.array(aliases, dtype=object),
                          _a("order_aliases")),
        "stable": (("speed",), stable.astype(np.int8),
                   _a("stable")),
        "base_frequency": (("speed",), f0,
                           _a("base_frequency")),
        "period": (("speed",), period,
                   _a("period")),
        "period_is_exact": (("speed",), exact,
                            _a("period_is_exact")),
    }
    if kept.size:
        data["time"] = (("history_speed", "cycle_fraction"), time[kept], _a("time"))
    if "bearing_position" in response:
        bp = response["bearing_position"]
        xyz_dim = [d for d in bp.dims if d != "bearing"][0]
        data["bearing_position"] = (("bearing", "xyz"), bp.transpose("bearing", xyz_dim).values,
                                    _a("bearing_position"))
        coords["xyz"] = ("xyz", np.array(["x", "y", "z"], dtype=object),
                         _a("xyz"))

    for name in CARRIED:                       # per-speed checks of the response, as written
        if name in response:
            var = response[name]
            data[name] = (var.dims, var.values, dict(var.attrs))

    for name in SIGNALS:
        if name not in response:
            continue
        var = response[name]
        dims = [d for d in var.dims if d != "line"]
        if dims[0] != "speed":
            dims = ["speed"] + [d for d in dims if d != "speed"]
        X = np.asarray(var.transpose(*dims, "line").values).astype(complex)
        Xm = merge_groups(X, groups, axis=-1)
        Xm[..., is_mean] = Xm[..., is_mean].real
        Xm = _masked(Xm, stable, np.nan + 0j)
        fb = mf.reshape((n_speed,) + (1,) * (len(dims) - 1) + (n_line,))
        mag = magnitude(Xm)
        d_line = tuple(dims) + ("line",)
        data[name] = (d_line, Xm, _a(name, **_component_units(name)))
        hist = np.full((kept.size,) + Xm.shape[1:-1] + (n_samp,), np.nan)
        p2p = np.full(Xm.shape[:-1], np.nan)
        for s in range(n_speed):
            if stable[s] and valid[s]:
                h = synthesize(Xm[s], mf[s], time[s])
                p2p[s] = h.max(axis=-1) - h.min(axis=-1)
                hist[kept == s] = h
        if kept.size:
            d_t = ("history_speed",) + tuple(dims[1:]) + ("cycle_fraction",)
            data[f"{name}_time"] = (d_t, hist, _a(f"{name}_time"))
        rms = np.sqrt(np.sum(line_rms(Xm, fb) ** 2, axis=-1))
        data[f"{name}_rms"] = (tuple(dims), rms, _a(f"{name}_rms"))
        data[f"{name}_peak_to_peak"] = (tuple(dims), p2p, _a(f"{name}_peak_to_peak"))
        idx, dmag = dominant_lines(mag, n_dominant, None if include_mean_in_dominant
                                   else is_mean)
        d_r = tuple(dims) + ("rank",)
        dfreq = np.where(idx >= 0, np.take_along_axis(
            np.broadcast_to(fb, mag.shape), np.maximum(idx, 0), axis=-1), np.nan)
        data[f"{name}_dominant_line"] = (d_r, idx, _a(f"{name}_dominant_line"))
        data[f"{name}_dominant_magnitude"] = (d_r, dmag, _a(f"{name}_dominant_magnitude"))
        data[f"{name}_dominant_frequency"] = (d_r, dfreq, _a(f"{name}_dominant_frequency"))

    out = xr.Dataset({k: (v[0], v[1], v[2]) for k, v in data.items()},
                     coords={k: (v[0], v[1], v[2]) for k, v in coords.items()})
    out.attrs.update({
        "history_samples": int(n_samp),
        "order_label_meshes": "; ".join([f"fe{i + 1} = {m}" for i, m in enumerate(meshes)]
                                        + [f"f_{s} = speed of shaft {s}" for s in shafts]),
        "merge_rtol": rtol,
        "amplitude_convention": "x(t) = Re sum_l X_l exp(i 2 pi f_l t), one-sided complex peak "
                                "amplitudes, phase at t = 0; 0 Hz line = mean (real)",
        "level_convention": "L = 20 log10(X_rms / X_ref) dB, X_rms = |X|/sqrt(2) (f > 0), |X| "
                            "(mean); X_ref = 1 N for forces, 1 N*m for moments",
        "unstable_speeds_rpm": ", ".join(f"{v:g}" for v in
                                         np.asarray(response["speed"].values)[~stable]) or "none",
    })
    for key in ("config_hash", "pipeline_version", "case", "input_torque", "torque"):
        if key in response.attrs:
            out.attrs[f"source_{key}"] = response.attrs[key]
    return with_derived(out)


def _component_units(name: str) -> dict[str, str]:
    """The split of the bearing-load units by component (an attribute of the load variables)."""
    return {"component_units": "Fx Fy Fz: N; Mx My Mz: N*m"} if name == "bearing_load" else {}


def derived_names(spectra: xr.Dataset) -> list[str]:
    """Names of the variables :func:`with_derived` computes from the complex lines
    (``S_magnitude``, ``S_phase``, ``S_level``) that ``spectra`` holds."""
    return [f"{name}_{kind}" for name in SIGNALS for kind in ("magnitude", "phase", "level")
            if f"{name}_{kind}" in spectra]


def with_derived(spectra: xr.Dataset) -> xr.Dataset:
    """``spectra`` with the magnitude |X|, phase arg X [deg] and level [dB] (loads and mesh
    force) of every complex signal S: ``S_magnitude``, ``S_phase``, ``S_level``
    (:func:`pipeline.signal.lines.magnitude`, :func:`~pipeline.signal.lines.phase_deg`,
    :func:`~pipeline.signal.lines.level_db` of the merged lines; NaN where S is NaN)."""
    out = spectra.copy()
    for name, (_, ref, _) in SIGNALS.items():
        if name not in spectra:
            continue
        var = spectra[name]
        X = var.values
        f = spectra["frequency"].transpose("speed", "line").values
        fb = f.reshape((f.shape[0],) + (1,) * (var.ndim - 2) + (f.shape[1],))
        if var.dims[0] != "speed" or var.dims[-1] != "line":
            raise ValueError(f"{name} must have dims (speed, ..., line), not {var.dims}")
        extra = _component_units(name)
        out[f"{name}_magnitude"] = (var.dims, magnitude(X), _a(f"{name}_magnitude", **extra))
        out[f"{name}_phase"] = (var.dims, phase_deg(X), _a(f"{name}_phase"))
        if ref is not None:
            out[f"{name}_level"] = (var.dims, level_db(X, fb),
                                    _a(f"{name}_level", reference=ref, amplitude="rms"))
    return out


def stored_spectra(spectra: xr.Dataset) -> xr.Dataset:
    """What the spectra stage writes: ``spectra`` less the variables :func:`with_derived`
    restores exactly from the complex lines (no redundant copies in the file)."""
    return spectra.drop_vars(derived_names(spectra))


def time_history(
    spectra: xr.Dataset, speed: float, signal: str = "bearing_load"
) -> tuple[np.ndarray, xr.DataArray]:
    """Time [s] and history of ``signal`` over the window at the computed speed nearest
    ``speed`` [rpm]: the stored history when the file holds that speed, else
    :func:`pipeline.signal.lines.synthesize` of the merged lines over the same
    ``history_samples`` samples of the stored ``period`` (the synthesis the stage runs, so
    the same numbers: exact for line spectra); NaN at an unstable speed."""
    sp = np.asarray(spectra["speed"].values, float)
    s = int(np.argmin(np.abs(sp - speed)))
    n = int(spectra.attrs["history_samples"])
    t = float(spectra["period"].values[s]) * (np.arange(n) / n)
    var = spectra[signal].isel(speed=s)
    dims = tuple(d for d in var.dims if d != "line") + ("cycle_fraction",)
    coords = {d: spectra[d].values for d in dims[:-1] if d in spectra.coords}
    if "history_speed" in spectra.coords:
        hit = np.flatnonzero(spectra["history_speed"].values == sp[s])
        if hit.size:
            stored = spectra[f"{signal}_time"].isel(history_speed=int(hit[0]))
            return t, stored.drop_vars([c for c in stored.coords if c not in coords])
    if bool(spectra["stable"].values[s]) and np.all(np.isfinite(
            spectra["frequency"].values[s])):
        values = synthesize(var.transpose(*dims[:-1], "line").values,
                            spectra["frequency"].values[s], t)
    else:
        values = np.full(var.shape[:-1] + (n,), np.nan)
    return t, xr.DataArray(values, dims=dims, coords=coords)


def dominant_lines_table(
    spectra: xr.Dataset, speed: float, *, signal: str = "bearing_load"
) -> list[dict[str, object]]:
    """Rows of the dominant-line table at the speed nearest ``speed`` [rpm].

    Each row: bearing (or mesh), component (loads), rank, order_label, frequency_Hz,
    magnitude, level_dB (when defined), phase_deg; an unstable speed gives rows with
    ``status = "UNSTABLE"`` and no values.
    """
    s = int(np.argmin(np.abs(spectra["speed"].values - speed)))
    sp = spectra.isel(speed=s)
    idx = sp[f"{signal}_dominant_line"]
    rows: list[dict[str, object]] = []
    other = [d for d in idx.dims if d != "rank"]
    for pos in np.ndindex(*idx.shape[:-1]):
        sel = dict(zip(other, pos, strict=True))
        base = {d: str(sp[d].values[p]) for d, p in sel.items()}
        if not bool(sp["stable"]):
            rows.append({**base, "status": "UNSTABLE"})
            continue
        for r in range(idx.shape[-1]):
            li = int(idx.values[pos + (r,)])
            if li < 0:
                continue
            X = complex(sp[signal].isel(**sel).values[li])
            row = {**base, "rank": r + 1, "order_label": str(sp["order_label"].values[li]),
                   "frequency_Hz": float(sp["frequency"].values[li]), "magnitude": abs(X),
                   "phase_deg": float(np.degrees(np.angle(X))), "status": "stable"}
            if f"{signal}_level" in sp:
                row["level_dB"] = float(sp[f"{signal}_level"].isel(**sel).values[li])
            rows.append(row)
    return rows


def format_dominant_table(rows: Sequence[Mapping[str, object]]) -> str:
    """Plain-text table of :func:`dominant_lines_table` rows (one line per row; units in the
    header: Hz, N or N*m, dB re 1 N / 1 N*m RMS, deg)."""
    head = (f"{'where':<14}{'rank':>5}  {'order':<14}{'f [Hz]':>12}{'|X| [N, N*m]':>15}"
            f"{'L [dB]':>9}{'phase [deg]':>13}")
    out = [head, "-" * len(head)]
    for r in rows:
        where = " ".join(str(r[k]) for k in ("bearing", "mesh", "component") if k in r)
        if r.get("status") != "stable":
            out.append(f"{where:<14}  UNSTABLE: no valid spectrum")
            continue
        level = f"{r['level_dB']:9.2f}" if "level_dB" in r else f"{'':>9}"
        out.append(f"{where:<14}{r['rank']:>5}  {r['order_label']:<14}{r['frequency_Hz']:12.3f}"
                   f"{r['magnitude']:15.5g}{level}{r['phase_deg']:13.2f}")
    return "\n".join(out)


def order_tracks(
    spectra: xr.Dataset, labels: Sequence[str] | None = None, *, signal: str = "bearing_load",
    quantity: str = "magnitude",
) -> xr.DataArray:
    """Amplitude (``quantity`` = magnitude, level or phase) of each order label vs speed.

    Returns the variable ``{signal}_{quantity}`` with its ``line`` dimension replaced by
    ``order_label`` (selected ``labels``, all by default); NaN at unstable speeds.
    """
    var = spectra[f"{signal}_{quantity}"].swap_dims(line="order_label")
    if labels is not None:
        var = var.sel(order_label=list(labels))
    return var


def as_spectra(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` itself when it is a spectra dataset (it has the ``order_label`` coordinate; its
    derived variables restored by :func:`with_derived` if it was read from a file), else
    :func:`compute_spectra` of the response dataset ``ds`` with the default options."""
    if "order_label" not in ds.coords:
        return compute_spectra(ds)
    return ds if "bearing_load_magnitude" in ds or "bearing_load" not in ds else with_derived(ds)


def speed_index(spectra: xr.Dataset, speed: float) -> int:
    """Index of ``speed`` [rpm] (relative match 1e-9) in ``spectra``; KeyError otherwise."""
    sp = np.asarray(spectra["speed"].values, float)
    hit = np.flatnonzero(np.abs(sp - speed) <= 1e-9 * max(abs(speed), 1.0))
    if hit.size == 0:
        raise KeyError(f"speed {speed:g} rpm is not in the dataset ({sp.tolist()})")
    return int(hit[0])


def bearing_positions(spectra: xr.Dataset) -> np.ndarray:
    """Bearing centres (bearing, xyz) [m] in the housing frame; NaN when the dataset has none."""
    if "bearing_position" in spectra:
        return np.asarray(spectra["bearing_position"].values, float)
    return np.full((spectra.sizes["bearing"], 3), np.nan)
