"""Reductions of line spectra to the curves gear analysts read (docs/report.md §5): the dynamic
factor K_v of a mesh, the RMS of the dynamic part of a signal, level differences in dB.

Every function takes the one-sided complex peak lines X_l of a steady state,
x(t) = Re Σ_l X_l e^{i 2π f_l t} (f_l ≥ 0; the 0 Hz line is the mean, real; docs/conventions.md
§2), as the response and spectra files hold them.

* **Dynamic factor** of a mesh (:func:`dynamic_factor`). From the lines F_l of the total mesh
  force along the STE direction (``mesh_force`` of the response file: elastic and viscous,
  the 0 Hz line being the static mesh force W = F_0)

      K_v = max_t F(t) / W,   t over one common period of the lines

  (the period of the first mesh, or the common period of several meshes' and shafts' lines;
  :func:`pipeline.dynamics.contact.minimum_over_period`, here applied to −F: the maximum of F
  is minus the minimum of −F, found by the same sampling and Newton refinement). K_v = 1 with no
  fluctuation; a single line F(t) = W + A cos(2π fe t + φ) gives K_v = 1 + A/W. It is the ratio
  of the largest dynamic to the static tooth load of ISO 6336-1's K_v, here from the computed
  steady state rather than the standard's empirical formula.
* **RMS of the dynamic part** (:func:`dynamic_rms`): x_dyn,RMS = √(Σ_{f_l > 0} |X_l|²/2), the
  RMS over the common period of x(t) − x̄ (Parseval; the 0 Hz mean, the static load, left
  out), optionally only over the lines above the noise floor (:mod:`pipeline.signal.floor`).
  Its level is 20 log10(x_dyn,RMS / X_ref) dB.
* **Level difference** (:func:`level_difference_db`): ΔL = 20 log10(|X| / |X_ref|) dB of a line
  X of a case against the same line X_ref of the reference case (the same in RMS or peak
  amplitude: the √2 cancels); NaN where either line is absent (zero, non-finite, or below the
  floor of its own signal).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.dynamics.contact import minimum_over_period

__all__ = ["DynamicFactor", "dynamic_factor", "dynamic_rms", "level_difference_db"]


@dataclass(frozen=True, eq=False)
class DynamicFactor:
    """Dynamic factor of the meshes at every speed (module docstring).

    maximum : max_t F_m(t) over the common period (n_speed, n_mesh) [N]
    static : W_m, the 0 Hz line of the mesh force (n_speed, n_mesh) [N]
    factor : K_v = maximum / static (n_speed, n_mesh) [1]; NaN where W_m ≤ 0 or the lines are
        not finite (unstable speeds)
    exact_period : True when the maximum was taken over the exact common period of the lines
        (False: over a long window, a lower bound of the true maximum)
    """

    maximum: np.ndarray
    static: np.ndarray
    factor: np.ndarray
    exact_period: bool


def dynamic_factor(frequencies: np.ndarray, first_mesh_frequency: np.ndarray,
                   lines: np.ndarray) -> DynamicFactor:
    """K_v = max_t F(t) / W of mesh-force lines (module docstring).

    Parameters
    ----------
    frequencies : f_l (n_speed, n_line) [Hz], the 0 Hz line included; every f_l a fixed
        multiple of the first mesh frequency over the speeds (one speed block)
    first_mesh_frequency : fe_1 (n_speed,) [Hz], > 0
    lines : F_{m,l} one-sided complex peak lines of the total mesh force (n_speed, n_mesh,
        n_line) [N]; NaN lines (unstable speeds) give NaN
    """
    x = np.asarray(lines, complex)
    f = np.atleast_2d(np.asarray(frequencies, float))
    fe = np.atleast_1d(np.asarray(first_mesh_frequency, float))
    rows = np.all(np.isfinite(f), axis=1) & np.isfinite(fe) & (fe > 0)
    finite = np.all(np.isfinite(x), axis=-1) & rows[:, None]
    maximum = np.full(x.shape[:2], np.nan)
    exact = True
    if rows.any():
        check = minimum_over_period(f[rows], fe[rows], -np.nan_to_num(x[rows]))
        maximum[rows] = -check.minimum
        exact = check.exact_period
    zero = np.all(f[rows] == 0, axis=0) if rows.any() else np.zeros(f.shape[1], bool)
    static = x[..., zero].real.sum(axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        factor = np.where(finite & (static > 0), maximum / static, np.nan)
    return DynamicFactor(np.where(finite, maximum, np.nan), np.where(finite, static, np.nan),
                         factor, bool(exact))


def dynamic_rms(lines: np.ndarray, frequency: np.ndarray,
                above: np.ndarray | None = None) -> np.ndarray:
    """RMS of the dynamic part √(Σ_{f_l > 0} |X_l|²/2) over the last axis [units of X].

    ``frequency`` [Hz] broadcasts against ``lines``; ``above`` (bool, the shape of ``lines``):
    the lines that count (e.g. :func:`pipeline.signal.floor.above_floor`), all dynamic lines
    when None. Non-finite lines count as absent; a signal whose every line is non-finite gives
    NaN (an unstable speed), one with no dynamic line 0.
    """
    x = np.asarray(lines)
    mag = np.abs(x)
    f = np.broadcast_to(np.asarray(frequency, float), mag.shape)
    keep = (f > 0) & np.isfinite(mag)
    if above is not None:
        keep &= np.asarray(above, bool)
    rms = np.sqrt(np.sum(np.where(keep, mag, 0.0) ** 2, axis=-1) / 2.0)
    return np.where(np.any(np.isfinite(mag), axis=-1), rms, np.nan)


def level_difference_db(lines: np.ndarray, reference: np.ndarray,
                        present: np.ndarray | None = None,
                        reference_present: np.ndarray | None = None) -> np.ndarray:
    """ΔL = 20 log10(|X| / |X_ref|) [dB] of lines X against the reference lines X_ref (same
    shape or broadcasting; module docstring). ``present`` / ``reference_present``: bool masks
    of the lines that are data (above the floor of their signal); NaN where a line of either
    side is absent, zero or not finite."""
    a = np.abs(np.asarray(lines))
    b = np.abs(np.asarray(reference))
    ok = np.isfinite(a) & np.isfinite(b) & (a > 0) & (b > 0)
    if present is not None:
        ok &= np.asarray(present, bool)
    if reference_present is not None:
        ok &= np.asarray(reference_present, bool)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(ok, 20.0 * np.log10(a / b), np.nan)
