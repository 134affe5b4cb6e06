"""Line spectra of angle-periodic signals (one-sided complex peak amplitudes).

Convention (docs/conventions.md §2): a signal x sampled at N equally spaced pinion angles over a
span of P mesh periods (end point excluded) is written

    x(θ₁) = Re Σ_{n ≥ 0} X_n exp(i n z₁ θ₁ / P),      order_n = n / P  (mesh orders),

with X_0 the mean, X_n = 2 c_n for 0 < n < N/2 and X_{N/2} = c_{N/2} (N even), where c_n are
the discrete Fourier coefficients (1/N) Σ_k x_k e^{−2πink/N}. At constant speed z₁θ₁ = 2π fe t,
so the same amplitudes are the line amplitudes at the frequencies order_n · fe.

For a signal known as a function of the angle (an interpolant, a closed form) rather than by
its samples, :func:`piecewise_lines` computes the same one-sided amplitudes of the continuous
signal, X_0 = c_0 and X_n = 2 c_n for every n ≥ 1 with

    c_n = (1/S) ∫_0^S x(θ₁) exp(−2πi n θ₁ / S) dθ₁,      S the span [rad],

by composite Gauss–Legendre quadrature on the segments between the signal's breakpoints
(where it may jump or kink), refined until the lines stop changing.
:func:`sampled_line_convergence` estimates how converged the DFT lines of samples are.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

#: Gauss–Legendre nodes per sub-segment of :func:`piecewise_lines`.
GAUSS_NODES = 8
#: Largest phase change [rad] of the top line over one sub-segment at the first refinement
#: (8-node Gauss–Legendre integrates e^{iφ} over π to ~1e-10, the next refinement to rounding).
_PHASE_PER_SEGMENT = math.pi


def line_amplitudes(signal, mesh_periods: int = 1):
    """Orders [mesh orders] and one-sided complex amplitudes of a periodic sampled signal.

    Parameters
    ----------
    signal : array (..., N)
        Samples over the span along the last axis (end point excluded); any unit.
    mesh_periods : int
        Number of mesh periods P in the span.

    Returns
    -------
    orders : array (N//2 + 1,), 1
    amplitudes : complex array (..., N//2 + 1), unit of ``signal``
    """
    signal = np.asarray(signal, dtype=float)
    n = signal.shape[-1]
    coefficients = np.fft.rfft(signal, axis=-1) / n
    weights = np.full(coefficients.shape[-1], 2.0)
    weights[0] = 1.0
    if n % 2 == 0:
        weights[-1] = 1.0
    orders = np.arange(coefficients.shape[-1]) / mesh_periods
    return orders, coefficients * weights


def synthesize(orders, amplitudes, mesh_phase):
    """Evaluate Re Σ X_n exp(i order_n · φ) at mesh phases φ = z₁θ₁ [rad]."""
    orders = np.asarray(orders, dtype=float)
    phase = np.asarray(mesh_phase, dtype=float)
    return np.real(np.exp(1j * np.multiply.outer(phase, orders)) @ np.asarray(amplitudes))


@dataclass(frozen=True)
class PiecewiseLines:
    """Fourier lines of continuous periodic signals (:func:`piecewise_lines`).

    Attributes
    ----------
    amplitudes : complex array (n_signals, n_lines)
        One-sided complex peak amplitudes X_n, n = 0 … n_lines − 1 (span harmonics), unit of
        the signals.
    convergence : float, 1
        Largest change of a line between the last two refinements, relative to the largest
        fluctuating line (n ≥ 1) of its signal; the error of the returned (finer) lines is
        smaller still.
    nodes : int
        Quadrature nodes over the span at the last refinement.
    converged : bool
        ``convergence`` reached the tolerance within the node limit.
    """

    amplitudes: np.ndarray
    convergence: float
    nodes: int
    converged: bool


def piecewise_lines(evaluate: Callable[[np.ndarray], np.ndarray], breakpoints, span: float,
                    n_lines: int, tolerance: float = 1e-9,
                    max_nodes: int = 2**21) -> PiecewiseLines:
    """Lines of periodic signals that are smooth between known breakpoints.

    On each segment [b_j, b_j+1] between consecutive breakpoints (periodically: the last
    segment wraps to b_0 + S) the integrand x(θ) exp(−2πinθ/S) is smooth, so composite
    Gauss–Legendre quadrature with ``GAUSS_NODES`` nodes per sub-segment converges
    exponentially, and a jump or kink at a breakpoint costs nothing (no node lies on it).
    The first refinement cuts each segment so that the top line's phase changes by at most
    π over a sub-segment; each refinement halves the sub-segments, until the largest
    change of a line is below ``tolerance`` times the largest fluctuating line of its signal.
    A uniform resampling and FFT would instead converge like 1/M (jumps) or 1/M² (kinks) in
    the number M of samples. Polynomial pieces (a linear or cubic interpolant) are
    integrated to rounding at the first refinement already.

    Parameters
    ----------
    evaluate : callable
        θ (n,) [rad] → signals (n_signals, n); right-continuous at jumps is not needed (no
        node lies on a breakpoint).
    breakpoints : array, rad
        Angles where the signals may jump or kink (reduced modulo ``span``); may be empty
        for a smooth periodic signal (then four uniform segments).
    span : float, rad
        Period S.
    n_lines : int
        Number of lines n = 0 … n_lines − 1 (span harmonics; mesh order n / P over P mesh
        periods).
    tolerance : float, 1
    max_nodes : int
        Node limit: beyond it the last lines are returned with ``converged = False``.
    """
    if n_lines < 1:
        raise ValueError(f"n_lines must be at least 1, got {n_lines}")
    edges = np.unique(np.mod(np.asarray(breakpoints, dtype=float), span))
    if edges.size == 0:
        edges = np.arange(4) * span / 4
    edges = np.append(edges, edges[0] + span)
    widths = np.diff(edges)
    keep = widths > 1e-12 * span
    starts, widths = edges[:-1][keep], widths[keep]
    rate = 2.0 * math.pi * max(n_lines - 1, 1) / span  # phase of the top line per radian
    pieces = np.maximum(1, np.ceil(widths * rate / _PHASE_PER_SEGMENT)).astype(int)
    x_gl, w_gl = np.polynomial.legendre.leggauss(GAUSS_NODES)
    previous = None
    while True:
        theta, weight = _composite_nodes(starts, widths, pieces, x_gl, w_gl)
        values = np.atleast_2d(np.asarray(evaluate(theta), dtype=float))
        lines = _lines_at_nodes(theta, weight, values, span, n_lines)
        if previous is not None:
            change = np.abs(lines - previous).max(axis=1)
            figure = float(np.max(change / _fluctuation_scale(lines)))
            if figure < tolerance or 2 * theta.size > max_nodes:
                return PiecewiseLines(lines, figure, theta.size, figure < tolerance)
        previous = lines
        pieces = 2 * pieces


def _composite_nodes(starts, widths, pieces, x_gl, w_gl):
    """Gauss–Legendre nodes and weights [rad] of every sub-segment."""
    segment = np.repeat(np.arange(starts.size), pieces)
    local = np.arange(segment.size) - np.repeat(np.cumsum(pieces) - pieces, pieces)
    h = widths[segment] / pieces[segment]
    left = starts[segment] + local * h
    theta = (left[:, None] + 0.5 * h[:, None] * (x_gl[None, :] + 1.0)).ravel()
    weight = (0.5 * h[:, None] * w_gl[None, :]).ravel()
    return theta, weight


def _lines_at_nodes(theta, weight, values, span, n_lines):
    """X_0 = c_0, X_n = 2 c_n of c_n = (1/S) Σ w x e^{−2πinθ/S}, in blocks of lines."""
    weighted = np.ascontiguousarray((values * (weight / span)).T, dtype=complex)  # (n, signals)
    out = np.empty((values.shape[0], n_lines), dtype=complex)
    block = int(max(1, min(64, n_lines, 4_000_000 // max(theta.size, 1))))
    phase = np.exp(-2j * np.pi * theta / span)
    steps = np.empty((block, theta.size), dtype=complex)
    steps[0] = 1.0
    steps[1:] = phase
    base = np.cumprod(steps, axis=0)  # e^{-2πimθ/S}, m = 0 … block − 1 (rounding ~ m ε)
    shift = base[-1] * phase
    for start in range(0, n_lines, block):
        stop = min(start + block, n_lines)
        out[:, start:stop] = (base[:stop - start] @ weighted).T
        base *= shift
    out[:, 1:] *= 2.0
    return out


def _fluctuation_scale(lines) -> np.ndarray:
    """Largest fluctuating line of each signal (a floor of 1e-12 of the mean, and of the
    tiniest positive float, for a constant signal)."""
    fluctuating = np.abs(lines[:, 1:]).max(axis=1) if lines.shape[1] > 1 else 0.0
    return np.maximum(np.maximum(fluctuating, 1e-12 * np.abs(lines[:, 0])), 1e-300)


def sampled_line_convergence(signals) -> float:
    """Convergence figure [1] of the DFT lines of samples: the largest difference between the
    lines of all N samples and of every second one, over the lines n < N/8 (those the half
    grid samples at least four times per cycle), relative to the largest fluctuating line of
    each signal. It estimates the error of the N/2-sample lines, so it is an upper estimate
    for the N-sample ones (aliasing falls like 1/N for jumps, 1/N² for kinks). NaN for an odd
    N or N < 16.

    Parameters
    ----------
    signals : array (n_signals, N)
        Samples over the span, end point excluded.
    """
    signals = np.atleast_2d(np.asarray(signals, dtype=float))
    n = signals.shape[-1]
    if n % 2 or n < 16:
        return float("nan")
    _, full = line_amplitudes(signals)
    _, half = line_amplitudes(signals[:, ::2])
    top = n // 8
    change = np.abs(full[:, :top] - half[:, :top]).max(axis=1)
    return float(np.max(change / _fluctuation_scale(full)))
