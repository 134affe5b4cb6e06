"""Contact-loss check: the smallest dynamic mesh force over a period of the steady state.

The linear mesh model holds while every mesh stays in compression. From the one-sided complex
peak lines of the total mesh force, F_m(t) = Re Σ_l F_{m,l} e^{i 2π f_l t} (f_l ≥ 0, the 0 Hz
line being the mean W_m), this module returns min_t F_m(t) over the common period of the lines
and the margin min_t F_m(t) / W_m: 1 means no fluctuation, 0 the onset of contact loss
(tooth separation; the linear result is no longer valid there), and below 0 the linear model
would pull the teeth together.

Time is measured in periods of the first mesh, τ = fe_0 t. Every line frequency is a fixed
multiple r_l = f_l / fe_0 of fe_0 at every speed of a call (the lattice of the solvers), so the
samples e^{i 2π r_l τ_k} are the same at every speed and the minimum over all speeds is one
matrix product. With rational r_l = a_l / b_l the signal repeats after τ = lcm(b_l) (the common
period); it is sampled with ``samples_per_cycle`` points per cycle of the highest line and the
sampled minimum refined by Newton steps on f'(τ) = 0 with the analytic derivatives of the line
sum (converged to round-off once the sampled trough is the global one). Ratios with no
small common denominator (or a common period needing more
than ``max_samples`` samples) are sampled over ``max_samples`` points instead, and the result
is marked as not exact (a sampled minimum is an upper bound of the true one).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

__all__ = ["ContactCheck", "common_period_in_mesh_periods", "minimum_over_period"]


@dataclass(frozen=True, eq=False)
class ContactCheck:
    """Smallest mesh force over the steady-state period.

    minimum : min_t F_m(t) (n_speed, n_mesh) [N]
    margin : min_t F_m(t) / W_m (n_speed, n_mesh) [1]; ≤ 0 is contact loss
    mean : W_m, the 0 Hz line (n_speed, n_mesh) [N]
    period : common period sampled, in periods of the first mesh [1]
    samples : time samples per period [1]
    exact_period : True when ``period`` is the exact common period of the lines
    """

    minimum: np.ndarray
    margin: np.ndarray
    mean: np.ndarray
    period: float
    samples: int
    exact_period: bool

    @property
    def loss(self) -> np.ndarray:
        """(n_speed, n_mesh) bool: the mesh force reaches zero within the period."""
        return ~(self.margin > 0)


def common_period_in_mesh_periods(ratios: np.ndarray, max_denominator: int = 100000,
                                  tol: float = 1e-9) -> int | None:
    """Smallest τ > 0 (in periods of the first mesh) with r_l τ whole for every ratio r_l
    [1]; None if some ratio is not a fraction with denominator ≤ ``max_denominator`` to
    ``tol`` (relative)."""
    period = 1
    for r in np.abs(np.asarray(ratios, float)):
        frac = Fraction(float(r)).limit_denominator(max_denominator)
        if abs(float(frac) - r) > tol * max(r, 1.0):
            return None
        period = period * frac.denominator // math.gcd(period, frac.denominator)
    return period


def minimum_over_period(frequencies: np.ndarray, first_mesh_frequency: np.ndarray,
                        lines: np.ndarray, samples_per_cycle: int = 16,
                        max_samples: int = 1 << 15, chunk: int = 256) -> ContactCheck:
    """Contact check of mesh-force lines (see the module docstring).

    Parameters
    ----------
    frequencies : f_l (n_speed, n_line) [Hz], the 0 Hz line included
    first_mesh_frequency : fe_0 (n_speed,) [Hz], > 0
    lines : F_{m,l} one-sided complex peak lines (n_speed, n_mesh, n_line) [N]
    samples_per_cycle : samples per cycle of the highest line
    max_samples : cap on the samples of one period
    chunk : speeds per matrix product (memory ≈ chunk × n_mesh × samples × 8 bytes)

    Raises
    ------
    ValueError if the line ratios f_l/fe_0 differ between speeds, or fe_0 ≤ 0.
    """
    f = np.atleast_2d(np.asarray(frequencies, float))
    fe0 = np.atleast_1d(np.asarray(first_mesh_frequency, float))
    x = np.asarray(lines, complex)
    if np.any(fe0 <= 0):
        raise ValueError("the first mesh frequency must be positive at every speed")
    rel = f / fe0[:, None]
    r = rel[0]
    if not np.allclose(rel, r[None], rtol=1e-9, atol=1e-9):
        raise ValueError("line frequencies are not fixed multiples of the first mesh frequency")
    top = float(np.abs(r).max(initial=0.0))
    if top == 0.0:                                    # a constant force
        mean = x[..., 0].real if x.shape[-1] else np.zeros(x.shape[:2])
        return ContactCheck(mean, np.where(mean != 0, 1.0, 0.0), mean, 1.0, 1, True)
    period = common_period_in_mesh_periods(r)
    exact = period is not None
    n_t = max(8, int(math.ceil((period or 0) * top * samples_per_cycle)))
    if not exact or n_t > max_samples:
        exact, n_t = False, max_samples
        period = max_samples / (top * samples_per_cycle)
    tau = period * np.arange(n_t) / n_t
    phase = 2.0 * np.pi * r[:, None] * tau[None]
    cos, sin = np.cos(phase), np.sin(phase)           # (n_line, n_t)
    ns, nm, _ = x.shape
    minimum = np.empty((ns, nm))
    for s0 in range(0, ns, chunk):
        xs = x[s0:s0 + chunk].reshape(-1, x.shape[-1])
        sig = xs.real @ cos - xs.imag @ sin          # Re Σ X e^{iφ}  (rows, n_t)
        i = np.argmin(sig, axis=1)
        sampled = sig[np.arange(sig.shape[0]), i]
        minimum[s0:s0 + chunk] = np.minimum(sampled, _newton(xs, r, tau[i])).reshape(-1, nm)
    zero = np.flatnonzero(r == 0)
    mean = x[..., zero].real.sum(axis=-1) if zero.size else np.zeros((ns, nm))
    with np.errstate(divide="ignore", invalid="ignore"):
        margin = np.where(mean > 0, minimum / mean, -np.inf)
    return ContactCheck(minimum, margin, mean, float(period), int(n_t), bool(exact))


def _newton(x: np.ndarray, r: np.ndarray, tau: np.ndarray, steps: int = 4) -> np.ndarray:
    """Refine sampled minima: Newton steps on f'(τ) = 0 for f(τ) = Re Σ_l x_l e^{i2π r_l τ}
    from each row's sampled minimiser ``tau`` (rows where f'' ≤ 0 keep their τ); returns
    f at the refined τ (rows,)."""
    w = 2.0 * np.pi * r
    t = tau.astype(float).copy()
    for _ in range(steps):
        e = x * np.exp(1j * w[None] * t[:, None])
        d1 = (1j * w[None] * e).real.sum(axis=1)
        d2 = (-(w[None] ** 2) * e).real.sum(axis=1)
        step = np.where(d2 > 0, d1 / np.where(d2 > 0, d2, 1.0), 0.0)
        quarter = 0.5 * np.pi / max(float(np.abs(w).max()), 1e-300)  # a quarter cycle, top line
        t = t - np.clip(step, -quarter, quarter)
    return (x * np.exp(1j * w[None] * t[:, None])).real.sum(axis=1)
