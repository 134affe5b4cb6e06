"""Piecewise-cubic interpolants in NumPy alone: cubic splines and the monotone PCHIP.

The STE tables (:mod:`pipeline.excitation.table`) interpolate each torque level in angle with
a cubic spline and the levels in torque with PCHIP. SciPy's ``scipy.interpolate`` does both,
but importing it costs a process about 0.4 s (it pulls ``scipy.optimize``, ``scipy.special``
and ``scipy.spatial``), and the ``ste`` stage imports the table module for every mesh, with or
without a table. These are the same algorithms in the same operation order as SciPy's
``CubicSpline`` and ``PchipInterpolator`` (``scipy/interpolate/_cubic.py``, SciPy 1.17), so the
values agree to round-off (``tests/test_cubic.py`` compares them with SciPy's).

Each interpolant is a piecewise cubic on breakpoints x₀ < … < x_{n−1}: on [x_i, x_{i+1})

    p(x) = c₃ + c₂ s + c₁ s² + c₀ s³,   s = x − x_i,                              (1)

from the values y_i and first derivatives d_i (cubic Hermite form; h_i = x_{i+1} − x_i,
m_i = (y_{i+1} − y_i)/h_i, t_i = (d_i + d_{i+1} − 2 m_i)/h_i):

    c₀ = t_i / h_i,  c₁ = (m_i − d_i)/h_i − t_i,  c₂ = d_i,  c₃ = y_i.            (2)

Outside [x₀, x_{n−1}] the end pieces continue (or, for a periodic spline, x is first reduced
to x₀ + (x − x₀) mod (x_{n−1} − x₀)).

- **Cubic spline** (C², de Boor, *A Practical Guide to Splines*, ch. IV): the derivatives
  solve the tridiagonal system, for i = 1 … n−2,

      h_i d_{i−1} + 2 (h_{i−1} + h_i) d_i + h_{i−1} d_{i+1}
          = 3 (h_i m_{i−1} + h_{i−1} m_i),                                          (3)

  closed by the *not-a-knot* condition (a continuous third derivative at x₁ and x_{n−2}) or
  by periodicity (d₀ = d_{n−1}, y₀ = y_{n−1}; the cyclic system is condensed as in SciPy).
  Two points give the straight line, three points with not-a-knot the parabola.
- **PCHIP** (Fritsch & Carlson, SIAM J. Numer. Anal. 17 (1980) 238; Fritsch & Butland, SIAM
  J. Sci. Stat. Comput. 5 (1984) 300): d_i = 0 where m_{i−1} and m_i differ in sign or one is
  zero, else the weighted harmonic mean

      1/d_i = (w₁/m_{i−1} + w₂/m_i)/(w₁ + w₂),  w₁ = 2h_i + h_{i−1},  w₂ = h_i + 2h_{i−1};  (4)

  the end derivatives from the one-sided three-point formula, set to 0 where its sign differs
  from the end slope's and limited to 3 m where the slopes change sign (Moler, *Numerical
  Computing with MATLAB*, §3.6). Two points give the straight line. Monotone data give a
  monotone interpolant.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["PiecewiseCubic", "cubic_spline", "hermite", "pchip"]


@dataclass(frozen=True)
class PiecewiseCubic:
    """A piecewise cubic, eq. (1): ``coefficients[k, i]`` is c_k of piece i (trailing axes:
    the value's shape); ``periodic``: reduce x into the breakpoints' span first."""

    breaks: np.ndarray
    coefficients: np.ndarray
    periodic: bool = False

    def __call__(self, x) -> np.ndarray:
        """Values at ``x`` (shape ``x.shape + value shape``)."""
        x = np.asarray(x, dtype=float)
        b = self.breaks
        if self.periodic:
            x = b[0] + (x - b[0]) % (b[-1] - b[0])
        piece = np.clip(np.searchsorted(b, x, side="right") - 1, 0, b.size - 2)
        trailing = (slice(None),) * x.ndim + (None,) * (self.coefficients.ndim - 2)
        s = (x - b[piece])[trailing]
        c = self.coefficients[:, piece]
        # eq. (1) as a power sum, the order of SciPy's PPoly evaluation
        power = s
        out = c[3] + c[2] * power
        power = power * s
        out = out + c[1] * power
        power = power * s
        return out + c[0] * power


def hermite(x: np.ndarray, y: np.ndarray, slopes: np.ndarray,
            periodic: bool = False) -> PiecewiseCubic:
    """The cubic Hermite interpolant of values ``y`` and derivatives ``slopes`` at ``x``
    (axis 0), eq. (2)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    dx = np.diff(x).reshape((-1,) + (1,) * (y.ndim - 1))
    m = np.diff(y, axis=0) / dx
    t = (slopes[:-1] + slopes[1:] - 2 * m) / dx
    coefficients = np.stack((t / dx, (m - slopes[:-1]) / dx - t, slopes[:-1], y[:-1]))
    return PiecewiseCubic(x, coefficients, periodic)


def _tridiagonal(upper: np.ndarray, diagonal: np.ndarray, lower: np.ndarray,
                 rhs: np.ndarray) -> np.ndarray:
    """Solution of the tridiagonal system with ``diagonal[j]`` at (j, j), ``upper[j]`` at
    (j−1, j) and ``lower[j]`` at (j+1, j) (the band rows of LAPACK's ``gbsv``), by Gaussian
    elimination without pivoting (Thomas). The spline systems (3) are diagonally dominant
    except for a not-a-knot first or last row, whose elimination leaves the pivot
    h₀ + h₁ > 0."""
    n = diagonal.size
    up, diag, low = upper.tolist(), diagonal.tolist(), lower.tolist()
    right = rhs.tolist()
    for j in range(1, n):
        factor = low[j - 1] / diag[j - 1]
        diag[j] = diag[j] - factor * up[j]
        right[j] = right[j] - factor * right[j - 1]
    out = [0.0] * n
    out[-1] = right[-1] / diag[-1]
    for j in range(n - 2, -1, -1):
        out[j] = (right[j] - up[j + 1] * out[j + 1]) / diag[j]
    return np.array(out)


def _spline_slopes(x: np.ndarray, y: np.ndarray, periodic: bool) -> np.ndarray:
    """Node derivatives of the cubic spline through (x, y) (1-D), eq. (3)."""
    n = x.size
    dx = np.diff(x)
    m = np.diff(y) / dx
    if n == 2:  # the line (both end conditions give it)
        return np.array([m[0], m[0]])
    if n == 3 and periodic:
        return np.full(3, (m / dx).sum() / (1.0 / dx).sum())
    if n == 3:  # not-a-knot at both ends: the parabola through the three points
        a = np.array([[1.0, 1.0, 0.0], [dx[1], 2 * (dx[0] + dx[1]), dx[0]], [0.0, 1.0, 1.0]])
        b = np.array([2 * m[0], 3 * (dx[0] * m[1] + dx[1] * m[0]), 2 * m[1]])
        return np.linalg.solve(a, b)
    band = np.zeros((3, n))
    band[1, 1:-1] = 2 * (dx[:-1] + dx[1:])
    band[0, 2:] = dx[:-1]
    band[2, :-2] = dx[1:]
    b = np.empty(n)
    b[1:-1] = 3 * (dx[1:] * m[:-1] + dx[:-1] * m[1:])
    if periodic:  # n − 1 unknowns; the cyclic corner terms condensed out
        band = band[:, :-1]
        band[1, 0] = 2 * (dx[-1] + dx[0])
        band[0, 1] = dx[-1]
        b = b[:-1]
        b[0] = 3 * (dx[0] * m[-1] + dx[-1] * m[0])
        b[-1] = 3 * (dx[-1] * m[-2] + dx[-2] * m[-1])
        condensed = band[:, :-1]
        b1 = b[:-1]
        b2 = np.zeros_like(b1)
        b2[0] = -dx[0]
        b2[-1] = -dx[-3]
        s1 = _tridiagonal(*condensed, b1)
        s2 = _tridiagonal(*condensed, b2)
        last = ((b[-1] - dx[-2] * s1[0] - dx[-1] * s1[-1])
                / (2 * (dx[-1] + dx[-2]) + dx[-2] * s2[0] + dx[-1] * s2[-1]))
        slopes = np.empty(n)
        slopes[:-2] = s1 + last * s2
        slopes[-2] = last
        slopes[-1] = slopes[0]
        return slopes
    d = x[2] - x[0]  # not-a-knot at x₁
    band[1, 0] = dx[1]
    band[0, 1] = d
    b[0] = ((dx[0] + 2 * d) * dx[1] * m[0] + dx[0] ** 2 * m[1]) / d
    d = x[-1] - x[-3]  # not-a-knot at x_{n−2}
    band[1, -1] = dx[-2]
    band[2, -2] = d
    b[-1] = (dx[-1] ** 2 * m[-2] + (2 * d + dx[-1]) * dx[-2] * m[-1]) / d
    return _tridiagonal(*band, b)


def cubic_spline(x, y, periodic: bool = False) -> PiecewiseCubic:
    """The cubic spline through (``x``, ``y``), 1-D, ``x`` strictly increasing, ≥ 2 points:
    not-a-knot ends, or periodic (``y[0] == y[-1]``; evaluated modulo the span)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.ndim != 1 or x.shape != y.shape or x.size < 2 or np.any(np.diff(x) <= 0):
        raise ValueError("cubic_spline needs ≥ 2 strictly increasing x and one y per x")
    if periodic and y[0] != y[-1]:
        raise ValueError("a periodic spline needs y[0] == y[-1]")
    return hermite(x, y, _spline_slopes(x, y, periodic), periodic)


def _pchip_end(h0, h1, m0, m1) -> np.ndarray:
    """End derivative of PCHIP: the three-point formula, shape-preserving limits."""
    d = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    opposite = np.sign(d) != np.sign(m0)
    limit = ~opposite & (np.sign(m0) != np.sign(m1)) & (np.abs(d) > 3.0 * np.abs(m0))
    d[opposite] = 0.0
    d[limit] = 3.0 * m0[limit]
    return d


def pchip(x, y) -> PiecewiseCubic:
    """The monotone piecewise-cubic Hermite interpolant of ``y`` over ``x`` (axis 0 of ``y``;
    ``x`` strictly increasing, ≥ 2 points), eq. (4)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.ndim != 1 or y.shape[:1] != x.shape or x.size < 2 or np.any(np.diff(x) <= 0):
        raise ValueError("pchip needs ≥ 2 strictly increasing x and y with len(x) rows")
    values = y if y.ndim > 1 else y[:, None]
    xv = x.reshape((-1,) + (1,) * (values.ndim - 1))
    h = xv[1:] - xv[:-1]
    m = (values[1:] - values[:-1]) / h
    slopes = np.zeros_like(values)
    if x.size == 2:
        slopes[0] = m[0]
        slopes[1] = m[0]
    else:
        sign = np.sign(m)
        flat = (sign[1:] != sign[:-1]) | (m[1:] == 0) | (m[:-1] == 0)
        w1 = 2 * h[1:] + h[:-1]
        w2 = h[1:] + 2 * h[:-1]
        with np.errstate(divide="ignore", invalid="ignore"):
            mean = (w1 / m[:-1] + w2 / m[1:]) / (w1 + w2)
        slopes[1:-1][~flat] = 1.0 / mean[~flat]
        slopes[0] = _pchip_end(h[0], h[1], m[0], m[1])
        slopes[-1] = _pchip_end(h[-1], h[-2], m[-1], m[-2])
    return hermite(x, y, slopes.reshape(y.shape))
