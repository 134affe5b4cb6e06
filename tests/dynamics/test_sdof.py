"""Single-DoF references through the public API: the forced parametric oscillator and the
Mathieu stability tongues (B1, B2 of docs/validation.md §1)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from pipeline.dynamics import (
    MeshExcitation,
    ParametricInstability,
    displacement_output,
    floquet_multipliers,
    linear_system,
    modal_reduction,
    solve_harmonic_balance,
    stability_screen,
)
from pipeline.dynamics.newmark import solve_newmark
from pipeline.dynamics.options import SolverOptions
from pipeline.dynamics.spectral import solve_spectral

# docs/validation.md §1 table B2: Ω → (mean, |X1|, |X2|, |X3|), printed to 6 decimals
FORCED = {
    0.25: (0.999496, 0.106762, 0.000741, 0.000123),
    0.5: (0.997575, 0.132813, 0.025520, 0.001522),
    1.0: (1.006104, 0.991303, 0.024812, 0.000232),
    1.5: (1.013304, 0.077944, 0.001664, 0.000006),
}


def forced_oscillator(eps: float = 0.15):
    """x″ + 0.1x′ + k(t)x = k(t)s(t), k = 1 + eps cos Ωt, s = 1 + 0.1 cos Ωt, as a 'mesh'
    with D = [1], k̄ = 1 (mesh frequency Ω/2π)."""
    system = linear_system([[1.0]], [[1.0]], [[0.1]], [[1.0]], [1.0])
    return system, [MeshExcitation([1.0], [1.0, eps], [1.0, 0.1])]


def mathieu(zeta: float, eps: float):
    """x″ + 2ζx′ + (1 + ε cos Ωt)x = 0 (docs/validation.md §1)."""
    system = linear_system([[1.0]], [[1.0]], [[2.0 * zeta]], [[1.0]], [1.0])
    return system, modal_reduction(system), [MeshExcitation([1.0], [1.0, eps], [0.0])]


def check_table(amplitudes: np.ndarray) -> None:
    """Table values are rounded to 6 decimals: 1e-4 relative plus half a unit of the last
    printed digit (5e-7)."""
    ref = np.array(list(FORCED.values()))
    tol = 1e-4 * ref + 5e-7
    assert np.all(np.abs(amplitudes - ref) <= tol), np.abs(amplitudes - ref) / tol


def test_forced_parametric_oscillator_harmonic_balance():
    """Reference: forced parametric oscillator table B2 (docs/validation.md §1, HBM N = 40 and
    DOP853 cross-check); tolerance 1e-4 relative + 5e-7 absolute (rounding of the table)."""
    system, meshes = forced_oscillator()
    omega = np.array(list(FORCED))
    r = solve_harmonic_balance(system, meshes, omega / (2 * np.pi),
                               [displacement_output("x", [0], 1)], SolverOptions(harmonics=20))
    x = r.outputs["x"][:, 0]
    assert r.stable.all()
    np.testing.assert_array_equal(r.mesh_orders[:4, 0], [0, 1, 2, 3])
    check_table(np.abs(x[:, :4]))
    # D = [1]: the DTE is x itself; the mean line is real
    np.testing.assert_allclose(r.dte[:, 0, :4], x[:, :4], rtol=1e-12)
    assert np.all(np.abs(x[:, 0].imag) < 1e-15)
    # the direct (no modes) path gives the same lines
    rd = solve_harmonic_balance(system, meshes, omega / (2 * np.pi),
                                [displacement_output("x", [0], 1)],
                                SolverOptions(harmonics=20, reduction="direct"))
    np.testing.assert_allclose(rd.outputs["x"], r.outputs["x"], rtol=1e-10, atol=1e-14)


def test_forced_parametric_oscillator_newmark():
    """Reference: docs/validation.md §1 table B2 through the Newmark reference solver (150/300 steps
    per period, Richardson-extrapolated; 20 time constants of transient); tolerance 1e-4 relative
    + 5e-7 absolute (rounding of the table)."""
    system, meshes = forced_oscillator()
    omega = np.array(list(FORCED))
    r = solve_newmark(system, meshes, omega / (2 * np.pi), [displacement_output("x", [0], 1)],
                      SolverOptions(harmonics=3, steps_per_period=150, richardson=True),
                      transient_time_constants=20)
    check_table(np.abs(r.outputs["x"][:, 0, :4]))
    # the reported error estimate of the 300-step run: |X_2n − X_n|/3, below 0.1 %
    assert r.diagnostics["error_estimate"]["x"].max() < 1e-3


def test_spectral_iteration_converges_or_falls_back():
    """Reference: the direct reduced solve (same equations, docs/solvers.md §5). Away from resonance
    the Neumann series converges (radius < 1) to the direct result within 1e-9 relative
    (1e-11 absolute on lines ≪ 1); with ε = 0.5 at Ω = 1 the radius is ≈ 1.16 > 1: the speed
    falls back and still equals the direct solve, and Floquet confirms the system is stable
    there (radius ≥ 1 is not an instability). Iteration tolerance 1e-12 (the schema's 1e-10
    stops the series within ~1e-8 of the direct result)."""
    system, meshes = forced_oscillator(0.5)
    fe = np.array([0.25, 0.5, 1.0, 1.5]) / (2 * np.pi)
    out = [displacement_output("x", [0], 1)]
    rs = solve_spectral(system, meshes, fe, out, SolverOptions(harmonics=20, tolerance=1e-12))
    rd = solve_harmonic_balance(system, meshes, fe, out, SolverOptions(harmonics=20))
    d = rs.diagnostics
    np.testing.assert_array_equal(d["fell_back"], [False, False, True, False])
    assert d["converged"][[0, 1, 3]].all()
    assert d["radius_estimate"][2] > 1.0 > d["radius_estimate"][0]
    np.testing.assert_allclose(rs.outputs["x"], rd.outputs["x"], rtol=1e-9, atol=1e-11)
    assert rs.stable.all()
    mu = floquet_multipliers(modal_reduction(system), meshes, fe[2])
    assert np.abs(mu).max() < 1.0


def _edges(zeta, eps, centre, guess_lo, guess_hi):
    system, basis, meshes = mathieu(zeta, eps)

    def growth(omega):
        return np.abs(floquet_multipliers(basis, meshes, omega / (2 * np.pi))).max() - 1 - 1e-7

    assert growth(centre) > 0
    lo = brentq(growth, guess_lo, centre, xtol=1e-6)
    hi = brentq(growth, centre, guess_hi, xtol=1e-6)
    return lo, hi


@pytest.mark.parametrize("zeta, eps, centre, lo_ref, hi_ref", [
    (0.0, 0.2, 2.0, 1.9000, 2.0985),
    (0.02, 0.2, 2.0, 1.9075, 2.0895),
    (0.0, 0.4, 0.985, 0.96683, 1.00638),
])
def test_mathieu_tongue_edges(zeta, eps, centre, lo_ref, hi_ref):
    """Reference: Mathieu tongues B1 (docs/validation.md §1, DOP853 Floquet, grid ≈ 0.0015);
    edges found by Floquet multipliers through the public API within 0.5 %."""
    width = hi_ref - lo_ref
    lo, hi = _edges(zeta, eps, centre, lo_ref - 0.5 * width, hi_ref + 0.5 * width)
    assert abs(lo / lo_ref - 1) < 5e-3
    assert abs(hi / hi_ref - 1) < 5e-3


def test_stability_screen_and_marking_in_the_mathieu_tongue():
    """Reference: first-order threshold ε ρ > 4ζ (docs/solvers.md §6.1; ρ = 1 for the SDOF).
    ζ = 0.02, ε = 0.2: Ω = 2.0 is inside the tongue (1.9075, 2.0895) and flagged by the screen,
    confirmed by Floquet; the harmonic-balance result there is NaN (or raises), Newmark refuses
    it; Ω = 1.5 and
    Ω = 2.3 are stable and kept; ε = 0.06 < 4ζ = 0.08 opens no tongue."""
    system, basis, meshes = mathieu(0.02, 0.2)
    forced = [MeshExcitation([1.0], [1.0, 0.2], [1.0, 0.1])]
    fe = np.array([1.5, 2.0, 2.3]) / (2 * np.pi)
    flags, cands = stability_screen(basis, meshes, fe)
    np.testing.assert_array_equal(flags, [False, True, False])
    assert cands[1][0][:2] == (0, 1)
    r = solve_harmonic_balance(system, forced, fe, [displacement_output("x", [0], 1)])
    np.testing.assert_array_equal(r.stable, [True, False, True])
    assert "Floquet" in r.stability_reason[1]
    assert np.isnan(r.dte[1]).all() and np.isfinite(r.dte[[0, 2]]).all()
    with pytest.raises(ParametricInstability):
        solve_harmonic_balance(system, forced, fe, on_unstable="raise")
    with pytest.raises(ParametricInstability):
        solve_newmark(system, forced, fe[1], options=SolverOptions(steps_per_period=50))
    _, basis_w, weak = mathieu(0.02, 0.06)
    assert not stability_screen(basis_w, weak, fe)[0].any()
