"""Line spectra of the response stage: merged lines, levels, order labels, time histories.

Input (one case, torque and speed block, docs/conventions.md §5): coordinates ``speed`` [rpm],
``line``, ``mesh``, ``bearing``, ``component`` (Fx Fy Fz Mx My Mz, housing frame); variables
``frequency`` (speed, line) [Hz], ``mesh_order`` (line, mesh) [1], optionally
``shaft_order`` (line, shaft) [1] (sidebands), ``mesh_frequency`` (speed, mesh) [Hz],
the complex one-sided peak amplitudes ``bearing_load`` (speed, bearing, component, line)
[N or N*m], ``dynamic_transmission_error`` (speed, mesh, line) [m], ``mesh_force``
(speed, mesh, line) [N], ``bearing_position`` (bearing, xyz) [m] and ``stable`` (speed)
int8.

Conventions (stated once, used everywhere here and in :mod:`pipeline.export`):

- **Signal.** x(t) = Re Σ_l X_l exp(i 2π f_l t), f_l ≥ 0, X_l the one-sided complex *peak*
  amplitude, phase at t = 0. The 0 Hz line is the mean; after merging its amplitude is set to
  its real part (an imaginary part of a 0 Hz line does not enter x(t)).
- **Coincident lines.** Lattice lines a, b are the same physical line when
  |f_a − f_b| ≤ rtol · max(f_a, f_b) at *every* speed (default rtol = 1e-9); a line with
  f ≤ rtol · f_max (f_max the highest line frequency at that speed) is the 0 Hz line. Their
  complex amplitudes are summed exactly once (:func:`merge_groups`). A pair coincident at
  some speeds only (mesh frequency ratios that change with speed) is refused (ValueError):
  a gear train has fixed ratios, and a speed-dependent line set has no common ``line`` axis.
- **Magnitude** |X| [N, N*m, m]; **phase** arg X in degrees (−180, 180] at t = 0.
- **Level** L = 20 log10(X_rms / X_ref) [dB] with X_rms = |X|/√2 for f > 0 and |X| for the
  mean line (the RMS of a constant); X_ref = 1 N (F*), 1 N*m (M*), 1 N (mesh force). A zero
  amplitude gives −inf dB.
- **Order labels** from the representative lattice orders of each line, mesh orders k and
  shaft orders j of the response's ``shaft_order`` (fewest Σ|k| + Σ|j|, then
  lexicographically largest): positive terms first (meshes, then shafts), then negative
  ones, e.g. ``2·fe1``, ``fe2−fe1``, ``fe1+2·fe2``, sidebands ``fe1+2·f_input``,
  ``fe1−f_input``, ``mean``; fe1 is the first entry of the ``mesh`` coordinate, f_<shaft> the
  rotation frequency of that shaft (the mapping is kept in the attribute
  ``order_label_meshes``; :func:`order_label` is the one label function).
- **Common period.** The line frequencies are reduced to rationals of fe1 (continued
  fractions, denominator ≤ ``max_denominator``, relative error ≤ rtol); the base frequency
  f0 is their greatest common divisor and the window is one period 1/f0, sampled at
  ``samples_per_cycle`` samples per cycle of the highest line (at least 4 when capped by
  ``max_samples``). When the lines are not commensurate within tolerance, or one period
  would need more than ``max_samples`` samples even at 4 per cycle, the window is the
  longest one the sample budget resolves, capped at the beat period 1/Δf_min of the closest
  pair of lines (flag ``period_is_exact`` = 0; the RMS from the lines is then the long-time
  RMS, the peak-to-peak that of the window).
- **Command line** (the stage rule)::

      python -m pipeline.spectra --input response.nc --slice JSON --code FP --output s.nc

  Options are read from the slice (top level or under ``spectra``): ``merge_rtol``,
  ``n_dominant``, ``samples_per_cycle``, ``max_samples`` (defaults as
  :func:`compute_spectra`); unknown keys are ignored.
- **Unstable speeds** (``stable`` = 0, parametric instability): no steady-state spectrum
  exists. Every derived variable (magnitudes, levels, phases, time histories, RMS, peak-to-
  peak, dominant lines) is NaN / −1 there, the complex merged amplitudes too, and ``stable``
  is carried through; the dataset attribute ``unstable_speeds_rpm`` lists them.
"""

from __future__ import annotations

import json
import logging
import math
import sys
from collections.abc import Mapping, Sequence
from fractions import Fraction

import numpy as np
import xarray as xr

from pipeline.cli import run_stage, stage_parser
from pipeline.io import read_dataset

__all__ = [
    "SIGNALS",
    "base_frequency",
    "choose_window",
    "compute_spectra",
    "options_from_slice",
    "dominant_lines",
    "dominant_lines_table",
    "format_dominant_table",
    "group_coincident_lines",
    "level_db",
    "line_rms",
    "magnitude",
    "merge_groups",
    "order_label",
    "order_labels",
    "order_tracks",
    "phase_deg",
    "synthesize",
]

#: complex line variables of the response stage: (units, level reference or None, what)
SIGNALS: dict[str, tuple[str, str | None, str]] = {
    "bearing_load": ("N or N*m", "1 N (Fx Fy Fz) / 1 N*m (Mx My Mz)",
                     "load of the shaft on the housing at the bearing"),
    "mesh_force": ("N", "1 N", "dynamic mesh force"),
    "dynamic_transmission_error": ("m", None, "dynamic transmission error"),
}

MINUS = "\u2212"
DOT = "\u00b7"


# --- pure functions ---------------------------------------------------------------------

def magnitude(amplitude: np.ndarray) -> np.ndarray:
    """|X| of complex peak amplitudes [units of X]."""
    return np.abs(np.asarray(amplitude))


def phase_deg(amplitude: np.ndarray) -> np.ndarray:
    """arg X at t = 0 [deg], in (−180, 180]."""
    return np.degrees(np.angle(np.asarray(amplitude)))


def line_rms(amplitude: np.ndarray, frequency: np.ndarray) -> np.ndarray:
    """RMS of each line [units of X]: |X|/√2 for f > 0, |X| for the 0 Hz (mean) line.

    ``frequency`` [Hz] broadcasts against ``amplitude``.
    """
    mag = np.abs(np.asarray(amplitude))
    f = np.broadcast_to(np.asarray(frequency, float), mag.shape)
    return np.where(f > 0, mag / np.sqrt(2.0), mag)


def level_db(amplitude: np.ndarray, frequency: np.ndarray, reference: float = 1.0) -> np.ndarray:
    """Level 20 log10(X_rms / reference) [dB] of peak line amplitudes (see :func:`line_rms`).

    ``reference`` in the units of X (1 N or 1 N*m for the loads). Zero amplitude → −inf.
    """
    rms = line_rms(amplitude, frequency)
    with np.errstate(divide="ignore"):
        return 20.0 * np.log10(rms / reference)


def order_label(orders: Sequence[int], shaft_orders: Sequence[int] = (),
                shafts: Sequence[str] = ()) -> str:
    """Label of lattice orders: mesh orders k (e.g. (2, 0) → ``2·fe1``, (−1, 1) → ``fe2−fe1``)
    and shaft orders j of the shafts ``shafts`` (sidebands, e.g. k = (1, 0), j = (−2,) on
    shaft ``input`` → ``fe1−2·f_input``). The one label function of every format (ASCII forms
    by :func:`pipeline.export.ascii_label`: · → *, − → -).

    Positive terms first (meshes, then shafts), then the negative ones; all zero → ``mean``.
    """
    names = [f"fe{m + 1}" for m in range(len(orders))] + [f"f_{s}" for s in shafts]
    k = [int(v) for v in orders] + [int(v) for v in shaft_orders]
    if len(k) != len(names):
        raise ValueError(f"{len(shaft_orders)} shaft orders for {len(shafts)} shaft names")
    pos = [(names[m], c) for m, c in enumerate(k) if c > 0]
    neg = [(names[m], c) for m, c in enumerate(k) if c < 0]
    if not pos and not neg:
        return "mean"

    def term(name: str, c: int) -> str:
        c = abs(c)
        return name if c == 1 else f"{c}{DOT}{name}"

    text = "+".join(term(n, c) for n, c in pos)
    for n, c in neg:
        text += MINUS + term(n, c)
    return text if pos else MINUS + text[1:]


def order_labels(orders: np.ndarray, shaft_orders: np.ndarray | None = None,
                 shafts: Sequence[str] = ()) -> list[str]:
    """:func:`order_label` of each row of ``orders`` (n_line, n_mesh) and ``shaft_orders``
    (n_line, n_shaft)."""
    o = np.atleast_2d(np.asarray(orders, int))
    j = (np.zeros((o.shape[0], 0), int) if shaft_orders is None
         else np.asarray(shaft_orders, int).reshape(o.shape[0], -1))
    return [order_label(a, b, shafts) for a, b in zip(o, j, strict=True)]


def _representative(orders: np.ndarray) -> np.ndarray:
    """Row of ``orders`` with the fewest Σ|k_m|, then the lexicographically largest."""
    o = np.atleast_2d(np.asarray(orders, int))
    keys = sorted(range(o.shape[0]), key=lambda i: (int(np.abs(o[i]).sum()),
                                                     tuple(-int(v) for v in o[i])))
    return o[keys[0]]


def _groups_at(freq: np.ndarray, rtol: float) -> np.ndarray:
    """Group id of each line at one speed (lines sorted by frequency, chained when
    |f_a − f_b| ≤ rtol·max(f_a, f_b)); 0 Hz lines (f ≤ rtol·f_max) form one group."""
    f = np.asarray(freq, float)
    if np.any(f < 0) or not np.all(np.isfinite(f)):
        raise ValueError("line frequencies must be finite and ≥ 0 Hz")
    fmax = float(f.max()) if f.size else 0.0
    fz = np.where(f <= rtol * fmax, 0.0, f)
    order = np.argsort(fz, kind="stable")
    gid = np.empty(f.size, int)
    g = 0
    for j, idx in enumerate(order):
        if j > 0:
            prev = fz[order[j - 1]]
            cur = fz[idx]
            if cur - prev > rtol * max(cur, prev):
                g += 1
        gid[idx] = g
    return gid


def group_coincident_lines(frequency: np.ndarray, rtol: float = 1e-9) -> list[np.ndarray]:
    """Groups of line indices of equal physical frequency at every speed.

    Parameters
    ----------
    frequency : (n_speed, n_line) [Hz]
    rtol : relative tolerance (see the module docstring)

    Returns
    -------
    list of index arrays, sorted by frequency (at the first speed), each sorted.

    Raises
    ------
    ValueError
        Lines coincide at some speeds but not at others.
    """
    f = np.atleast_2d(np.asarray(frequency, float))
    ids = np.array([_groups_at(row, rtol) for row in f])
    _, inv = np.unique(ids.T, axis=0, return_inverse=True)
    inv = np.asarray(inv).reshape(-1)
    groups = [np.flatnonzero(inv == g) for g in range(int(inv.max()) + 1)]
    for row in ids:
        n_at_speed = np.unique(row).size
        if n_at_speed != len(groups):
            raise ValueError("spectral lines coincide at some speeds only (mesh frequency "
                             "ratios change with speed?); cannot merge onto one line axis")
    groups.sort(key=lambda mem: (float(f[0, mem].mean()), int(mem[0])))
    return groups


def merge_groups(values: np.ndarray, groups: Sequence[np.ndarray], axis: int = -1) -> np.ndarray:
    """Sum complex amplitudes over each group of lines along ``axis`` (each line exactly once).

    Returns an array with ``len(groups)`` entries along ``axis``.
    """
    v = np.moveaxis(np.asarray(values), axis, -1)
    out = np.stack([v[..., mem].sum(axis=-1) for mem in groups], axis=-1)
    return np.moveaxis(out, -1, axis)


def base_frequency(
    frequencies: np.ndarray,
    reference: float,
    *,
    rtol: float = 1e-9,
    max_denominator: int = 100_000,
) -> float | None:
    """Greatest common divisor f0 [Hz] of line frequencies, or None if not commensurate.

    Each f_l / reference is approximated by a fraction with denominator ≤ ``max_denominator``
    whose relative error must be ≤ rtol·max(1, f_l/reference); f0 = reference · gcd of the
    fractions (gcd of numerators over lcm of denominators). 0 Hz lines are ignored.
    """
    f = np.asarray(frequencies, float).ravel()
    f = f[f > 0]
    if f.size == 0 or reference <= 0:
        return None
    fracs = []
    for rel in f / reference:
        fr = Fraction(float(rel)).limit_denominator(max_denominator)
        if abs(float(fr) - rel) > rtol * max(1.0, rel) or fr == 0:
            return None
        fracs.append(fr)
    den = 1
    for fr in fracs:
        den = den * fr.denominator // math.gcd(den, fr.denominator)
    num = 0
    for fr in fracs:
        num = math.gcd(num, fr.numerator * (den // fr.denominator))
    return reference * num / den


def choose_window(
    frequencies: np.ndarray,
    reference: float,
    *,
    rtol: float = 1e-9,
    samples_per_cycle: int = 16,
    max_samples: int = 4096,
    min_samples: int = 256,
) -> tuple[float, int, bool]:
    """Time window [s], sample count and exactness flag for reconstructed histories.

    One common period 1/f0 (:func:`base_frequency`) with
    n = max(min_samples, samples_per_cycle · f_max/f0) samples when that fits in
    ``max_samples``, else ``max_samples`` samples if that still gives ≥ 4 samples per cycle of
    the highest line (the sampled RMS stays exact); otherwise (not commensurate, or too long)
    the window
    min(1/Δf_min, max_samples/(samples_per_cycle·f_max)) with ``max_samples`` samples and
    the flag False. Only 0 Hz lines → a window of 1 s with ``min_samples`` samples.
    """
    f = np.unique(np.asarray(frequencies, float).ravel())
    fpos = f[f > 0]
    if fpos.size == 0:
        return 1.0, min_samples, True
    fmax = float(fpos.max())
    f0 = base_frequency(fpos, reference, rtol=rtol)
    if f0 is not None:
        harmonics = fmax / f0
        n = max(min_samples, int(math.ceil(samples_per_cycle * harmonics)))
        if n <= max_samples:
            return 1.0 / f0, n, True
        if 4 * harmonics <= max_samples:
            return 1.0 / f0, max_samples, True
    gaps = np.diff(np.concatenate([[0.0], fpos]))
    beat = 1.0 / float(gaps.min())
    window = min(beat, max_samples / (samples_per_cycle * fmax))
    return window, max_samples, False


def synthesize(amplitude: np.ndarray, frequency: np.ndarray, time: np.ndarray) -> np.ndarray:
    """x(t) = Re Σ_l X_l exp(i 2π f_l t) (lines on the last axis of ``amplitude``).

    ``frequency`` (n_line,) [Hz], ``time`` (n_t,) [s]; returns (..., n_t) in the units of X.
    """
    X = np.asarray(amplitude)
    f = np.asarray(frequency, float)
    t = np.asarray(time, float)
    phase = np.exp(2j * np.pi * np.outer(f, t))
    return np.real(X @ phase)


#: per-speed checks of the response stage carried unchanged into the spectra file (the
#: report reads them there): contact-loss margin and flags, parametric stability margin
CARRIED = ("minimum_mesh_force", "contact_margin", "contact_loss", "stability_margin")


def _masked(values: np.ndarray, stable: np.ndarray, fill=np.nan) -> np.ndarray:
    """Set the entries of unstable speeds (first axis) to ``fill``."""
    out = np.array(values, copy=True)
    out[~stable] = fill
    return out


# --- stage function ---------------------------------------------------------------------

def _a(units: str, long_name: str, **extra) -> dict[str, str]:
    return {"units": units, "long_name": long_name, **extra}


def compute_spectra(
    response: xr.Dataset,
    *,
    rtol: float = 1e-9,
    n_dominant: int = 5,
    samples_per_cycle: int = 16,
    max_samples: int = 4096,
    include_mean_in_dominant: bool = False,
) -> xr.Dataset:
    """Spectra of one response block (see the module docstring for every convention).

    Parameters
    ----------
    response : response-stage dataset (docs/conventions.md §5)
    rtol : relative tolerance of coincident line frequencies and of commensurability
    n_dominant : number of dominant lines per bearing/component (and per mesh)
    samples_per_cycle, max_samples : sampling of the reconstructed time histories
    include_mean_in_dominant : rank the 0 Hz line among the dominant lines (default no)

    Returns
    -------
    xarray.Dataset with coordinates ``speed``, ``line`` (merged), ``order_label`` (line),
    ``mesh``, ``bearing``, ``component``, ``cycle_fraction``, ``rank``; variables
    ``frequency``, ``mesh_order``, ``mesh_frequency``, ``line_multiplicity``,
    ``order_aliases``, ``stable``, ``base_frequency``, ``period``, ``period_is_exact``,
    ``time``, ``bearing_position`` and, for each signal S of :data:`SIGNALS` present, ``S``
    (merged complex), ``S_magnitude``, ``S_phase``, ``S_level`` (loads only), ``S_time``,
    ``S_rms``, ``S_peak_to_peak``, ``S_dominant_line``, ``S_dominant_magnitude``,
    ``S_dominant_frequency``.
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
    rep_all = np.array([_representative(orders_in[mem])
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

    coords = {
        "speed": ("speed", response["speed"].values, dict(response["speed"].attrs) or
                  _a("rpm", "input shaft speed")),
        "line": ("line", np.arange(n_line), _a("1", "merged spectral line index")),
        "order_label": ("line", np.array(labels, dtype=object),
                        _a("1", "order label of the line (fe1 = first mesh, ...)")),
        "mesh": ("mesh", np.array(meshes, dtype=object), _a("1", "gear mesh name")),
        "cycle_fraction": ("cycle_fraction", frac,
                           _a("1", "fraction of the reconstruction window (time/period)")),
        "rank": ("rank", np.arange(n_dominant), _a("1", "rank of the line by magnitude")),
    }
    if shafts:      # sidebands: shaft orders of the representative lattice point
        coords["sideband_shaft"] = ("sideband_shaft", np.array(shafts, dtype=object),
                                    _a("1", "shafts whose rotation orders label sidebands "
                                       "(f_<shaft> in the labels)"))
    for name in ("bearing", "component"):
        if name in response.coords:
            coords[name] = (name, np.array([str(v) for v in response[name].values],
                                           dtype=object),
                            _a("1", "bearing name" if name == "bearing" else
                               "load component in the housing frame (Fx Fy Fz Mx My Mz)"))
    data: dict[str, tuple] = {
        "frequency": (("speed", "line"), mf, _a("Hz", "frequency of the spectral line")),
        "mesh_order": (("line", "mesh"), rep,
                       _a("1", "mesh order of the spectral line for each mesh "
                          "(representative lattice point)")),
        "mesh_frequency": (("speed", "mesh"), fe, _a("Hz", "mesh frequency")),
        **({"shaft_order": (("line", "sideband_shaft"), rep_all[:, nm:],
                            _a("1", "shaft rotation order of the spectral line for each "
                               "sideband shaft (representative lattice point)"))}
           if shafts else {}),
        "line_multiplicity": (("line",), np.array([m.size for m in groups]),
                              _a("1", "number of lattice lines summed into the line")),
        "order_aliases": (("line",), np.array(aliases, dtype=object),
                          _a("1", "order labels of every lattice line summed into the line")),
        "stable": (("speed",), stable.astype(np.int8),
                   _a("1", "1 = stable steady state; 0 = parametrically unstable, "
                      "no valid spectrum (derived values NaN)")),
        "base_frequency": (("speed",), f0,
                           _a("Hz", "base frequency f0 (gcd of the line frequencies); NaN "
                              "when not commensurate within tolerance")),
        "period": (("speed",), period,
                   _a("s", "reconstruction window: one common period 1/f0, or the long "
                      "window when period_is_exact = 0")),
        "period_is_exact": (("speed",), exact,
                            _a("1", "1 = window is one exact common period of all lines")),
        "time": (("speed", "cycle_fraction"), time,
                 _a("s", "time of the reconstructed histories (t = 0 at pinion angle 0)")),
    }
    if "bearing_position" in response:
        bp = response["bearing_position"]
        xyz_dim = [d for d in bp.dims if d != "bearing"][0]
        data["bearing_position"] = (("bearing", "xyz"), bp.transpose("bearing", xyz_dim).values,
                                    _a("m", "bearing centre in the housing frame"))
        coords["xyz"] = ("xyz", np.array(["x", "y", "z"], dtype=object),
                         _a("1", "housing frame axis"))

    for name in CARRIED:                       # per-speed checks of the response, as written
        if name in response:
            var = response[name]
            data[name] = (var.dims, var.values, dict(var.attrs))

    for name, (units, ref, what) in SIGNALS.items():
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
        extra = ({"component_units": "Fx Fy Fz: N; Mx My Mz: N*m"}
                 if name == "bearing_load" else {})
        data[name] = (d_line, Xm, _a(units, f"{what} (merged line amplitude, one-sided complex "
                                     "peak)", **extra))
        data[f"{name}_magnitude"] = (d_line, mag, _a(units, f"{what}: line magnitude |X| "
                                                     "(peak)", **extra))
        data[f"{name}_phase"] = (d_line, phase_deg(Xm),
                                 _a("degree", f"{what}: line phase arg X at t = 0"))
        if ref is not None:
            data[f"{name}_level"] = (d_line, level_db(Xm, fb),
                                     _a("dB", f"{what}: line level 20 log10(X_rms/X_ref), "
                                        f"re {ref} RMS", reference=ref, amplitude="rms"))
        hist = np.full(Xm.shape[:-1] + (n_samp,), np.nan)
        for s in range(n_speed):
            if stable[s] and valid[s]:
                hist[s] = synthesize(Xm[s], mf[s], time[s])
        d_t = tuple(dims) + ("cycle_fraction",)
        data[f"{name}_time"] = (d_t, hist, _a(units, f"{what}: reconstructed time history "
                                              "over the window"))
        rms = np.sqrt(np.sum(line_rms(Xm, fb) ** 2, axis=-1))
        data[f"{name}_rms"] = (tuple(dims), rms,
                               _a(units, f"{what}: RMS over the common period (from the lines, "
                                  "mean included)"))
        data[f"{name}_peak_to_peak"] = (tuple(dims), hist.max(axis=-1) - hist.min(axis=-1),
                                        _a(units, f"{what}: peak-to-peak of the reconstructed "
                                           "history over the window"))
        idx, dmag = dominant_lines(mag, n_dominant, None if include_mean_in_dominant
                                   else is_mean)
        d_r = tuple(dims) + ("rank",)
        dfreq = np.where(idx >= 0, np.take_along_axis(
            np.broadcast_to(fb, mag.shape), np.maximum(idx, 0), axis=-1), np.nan)
        data[f"{name}_dominant_line"] = (d_r, idx, _a("1", f"{what}: merged line index of the "
                                                      "dominant lines (−1 = none/unstable)"))
        data[f"{name}_dominant_magnitude"] = (d_r, dmag, _a(units, f"{what}: magnitude of the "
                                                            "dominant lines"))
        data[f"{name}_dominant_frequency"] = (d_r, dfreq, _a("Hz", f"{what}: frequency of the "
                                                             "dominant lines"))

    out = xr.Dataset({k: (v[0], v[1], v[2]) for k, v in data.items()},
                     coords={k: (v[0], v[1], v[2]) for k, v in coords.items()})
    out.attrs.update({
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
    return out


def dominant_lines(
    mag: np.ndarray, n: int, exclude: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Indices and magnitudes of the ``n`` largest lines along the last axis.

    ``exclude`` (n_line,) bool marks lines left out (the mean line). NaN magnitudes (unstable
    speeds) and missing ranks give index −1 and magnitude NaN.
    """
    m = np.array(mag, float, copy=True)
    if exclude is not None:
        m[..., np.asarray(exclude, bool)] = np.nan
    key = np.where(np.isnan(m), -np.inf, m)
    order = np.argsort(-key, axis=-1, kind="stable")[..., :n]
    vals = np.take_along_axis(m, order, axis=-1)
    idx = np.where(np.isnan(vals), -1, order)
    if order.shape[-1] < n:
        pad = n - order.shape[-1]
        idx = np.concatenate([idx, np.full(idx.shape[:-1] + (pad,), -1)], axis=-1)
        vals = np.concatenate([vals, np.full(vals.shape[:-1] + (pad,), np.nan)], axis=-1)
    return idx, vals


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


def options_from_slice(piece: Mapping) -> dict[str, float | int]:
    """Keyword arguments of :func:`compute_spectra` found in a config slice (top level or
    under ``spectra``): merge_rtol → rtol, n_dominant, samples_per_cycle, max_samples."""
    src = dict(piece.get("spectra", {})) if isinstance(piece.get("spectra"), Mapping) else {}
    src = {**{k: v for k, v in piece.items() if k != "spectra"}, **src}
    out: dict[str, float | int] = {}
    if "merge_rtol" in src:
        out["rtol"] = float(src["merge_rtol"])
    for key in ("n_dominant", "samples_per_cycle", "max_samples"):
        if key in src:
            out[key] = int(src[key])
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point of the spectra stage (see the module docstring)."""
    parser = stage_parser("pipeline.spectra", __doc__, slice_required=False)
    parser.add_argument("--input", required=True, help="response-stage NetCDF file")
    parser.add_argument("--export", default=None,
                        help="also export the bearing loads (CSV, NetCDF, Nastran) to this folder")
    parser.add_argument("--case", default="", help="case name (export file names)")
    parser.add_argument("--torque", type=float, default=None, help="input torque [N*m] (export)")
    args = parser.parse_args(argv)
    log = logging.getLogger("pipeline.spectra")
    ds = run_stage("spectra", args, lambda piece: compute_spectra(
        read_dataset(args.input), **options_from_slice(piece)), log)
    if args.export:
        from pipeline.export import export_case

        manifest = export_case(ds, args.export, case=args.case, torque=args.torque,
                               config_slice=json.loads(args.slice), code=args.code)
        log.info("exported %d speeds to %s", len(manifest), args.export)
    if ds.attrs["unstable_speeds_rpm"] != "none":
        log.warning("unstable speeds (flagged, no valid spectrum): %s rpm",
                    ds.attrs["unstable_speeds_rpm"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
