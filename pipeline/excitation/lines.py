"""Mesh stiffness (eq. 5) and the Fourier lines of an excitation from its own definition.

The mesh stiffness along the STE measuring direction is the central difference of the STE
at the driver torques T₁(1 − s), T₁, T₁(1 + s):

    k(θ₁) = [T₁(1 + s) − T₁(1 − s)] / ( r [STE(T₁(1 + s), θ₁) − STE(T₁(1 − s), θ₁)] )   (eq. 5)

with r = r_b1 (eq. 4) or rm₁ (bevel, eq. 6). k is a nonlinear function (1/ΔSTE) of the STE,
so the lines of k are not those of the STE's lines: for an excitation known as a function of
the angle (an STE table's interpolant, the synthetic signals) :func:`mesh_lines` computes the
lines of the functions k(θ₁) and STE(T₁, θ₁) themselves by quadrature between the
breakpoints of the interpolant (:func:`pipeline.signal.fourier.piecewise_lines`), independently of
the angle grid of the stored curves. For a piecewise-linear table interpolant the STE lines
would have a closed form segment by segment, but those of 1/ΔSTE (a reciprocal of a linear
function) do not, whereas the Gauss–Legendre quadrature serves both, and a spline or PCHIP
piece, to rounding, with a convergence figure that says so.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from pipeline.signal.fourier import PiecewiseLines, piecewise_lines

#: Refinement stops when no line changes by more than this fraction of the largest
#: fluctuating line of its signal.
LINE_TOLERANCE = 1e-9
#: Mesh orders stored for an excitation with lines from its definition, at least: the schema's
#: largest ``solver.harmonics`` (64), so that every harmonic the response may use is there
#: whatever ``ste.points_per_period``.
MIN_LINE_ORDERS = 64


class ExcitationLineError(ValueError):
    """The excitation gives a non-positive or non-finite stiffness between the stored angles."""


def central_difference_stiffness(torques, ste, radius):
    """Mesh stiffness [N/m] by the central difference of eq. 5.

    Parameters
    ----------
    torques : array (3,), N·m
        Driver torques T − ΔT, T, T + ΔT.
    ste : array (3, n), m
        Loaded STE at those torques.
    radius : float, m
        r_b1 (cylindrical) or rm₁ (bevel).
    """
    torques = np.asarray(torques, dtype=float)
    ste = np.asarray(ste, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return (torques[2] - torques[0]) / (radius * (ste[2] - ste[0]))


def line_count(points_per_period: int, mesh_periods: int) -> int:
    """Number of stored lines (span harmonics 0 … P·max(points_per_period // 2, 64)) of an
    excitation whose lines come from its definition."""
    return mesh_periods * max(points_per_period // 2, MIN_LINE_ORDERS) + 1


def mesh_lines(ste_at: Callable[[np.ndarray], np.ndarray], torques, radius: float,
               breakpoints, span: float, n_lines: int,
               tolerance: float = LINE_TOLERANCE) -> PiecewiseLines:
    """Lines of the mesh stiffness k(θ₁) (eq. 5) and of the loaded STE at T₁.

    Parameters
    ----------
    ste_at : callable
        Pinion angles (n,) [rad] → STE (3, n) [m] at ``torques``.
    torques : array (3,), N·m
        T₁(1 − s), T₁, T₁(1 + s).
    radius : float, m
        r_b1 or rm₁.
    breakpoints : array, rad
        Angles where the STE may jump or kink (empty for a smooth signal).
    span : float, rad
        Angle period of the signal (P mesh periods).
    n_lines : int
        Span harmonics 0 … n_lines − 1.
    tolerance : float, 1

    Returns
    -------
    PiecewiseLines
        ``amplitudes[0]`` the stiffness lines [N/m], ``amplitudes[1]`` the STE lines [m].

    Raises
    ------
    ExcitationLineError
        k ≤ 0 or not finite at a quadrature node.
    """
    def evaluate(theta):
        ste = ste_at(theta)
        k = central_difference_stiffness(torques, ste, radius)
        bad = ~np.isfinite(k) | (k <= 0)
        if np.any(bad):
            where = int(np.flatnonzero(bad)[0])
            raise ExcitationLineError(
                f"the STE does not grow with torque at pinion angle "
                f"{np.degrees(theta[where]):.6g} deg (k = {k[where]:.4g} N/m): for a table, a "
                f"spline ringing next to a step between two rows? mark the jump by a repeated "
                f"angle or set excitation.interpolation: linear")
        return np.stack([k, ste[1]])

    return piecewise_lines(evaluate, breakpoints, span, n_lines, tolerance)
