"""Line library: levels, phases, order labels, coincident lines, common periods, synthesis.

Pure functions on arrays of spectral lines (no dataset, no file); the spectra of a response
file are built from them by :func:`pipeline.signal.line_spectra.compute_spectra`.

Conventions (stated once, used everywhere here, in :mod:`pipeline.signal.line_spectra` and in
:mod:`pipeline.stages.export`):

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
- **Order labels** from the representative lattice orders of each line
  (:func:`representative_orders`), mesh orders k and shaft orders j of the response's
  ``shaft_order`` (fewest Σ|k| + Σ|j|, then lexicographically largest): positive terms first
  (meshes, then shafts), then negative ones, e.g. ``2·fe1``, ``fe2−fe1``, ``fe1+2·fe2``,
  sidebands ``fe1+2·f_input``, ``fe1−f_input``, ``mean``; fe1 is the first entry of the
  ``mesh`` coordinate, f_<shaft> the rotation frequency of that shaft (the mapping is kept in
  the spectra's attribute ``order_label_meshes``; :func:`order_label` is the one label
  function).
- **Common period.** The line frequencies are reduced to rationals of fe1 (continued
  fractions, denominator ≤ ``max_denominator``, relative error ≤ rtol); the base frequency
  f0 is their greatest common divisor and the window is one period 1/f0, sampled at
  ``samples_per_cycle`` samples per cycle of the highest line (at least 4 when capped by
  ``max_samples``). When the lines are not commensurate within tolerance, or one period
  would need more than ``max_samples`` samples even at 4 per cycle, the window is the
  longest one the sample budget resolves, capped at the beat period 1/Δf_min of the closest
  pair of lines (flag ``period_is_exact`` = 0; the RMS from the lines is then the long-time
  RMS, the peak-to-peak that of the window).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction

import numpy as np

__all__ = [
    "ascii_label",
    "base_frequency",
    "choose_window",
    "dominant_lines",
    "group_coincident_lines",
    "level_db",
    "line_rms",
    "magnitude",
    "merge_groups",
    "order_label",
    "order_labels",
    "phase_deg",
    "representative_orders",
    "synthesize",
]

MINUS = "\u2212"
DOT = "\u00b7"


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
    by :func:`ascii_label`: · → *, − → -).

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


def ascii_label(label: str) -> str:
    """Order label of :func:`order_label` in ASCII (· → *, − → -), for Nastran comments."""
    return label.replace(DOT, "*").replace(MINUS, "-")


def representative_orders(orders: np.ndarray) -> np.ndarray:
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
