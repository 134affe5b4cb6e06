"""Parametric stability at every speed (Magnus monodromy of the reduced modal system) and the
Newmark periodicity check: Mathieu tongues against their closed forms, a 2-DoF gear pair
against an independent DOP853 monodromy, the Magnus integrator against DOP853 with damping,
gyroscopic terms and two meshes."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from pipeline.dynamics import (
    MeshExcitation,
    floquet_multipliers,
    linear_system,
    modal_reduction,
    solve_harmonic_balance,
    stability_screen,
)
from pipeline.dynamics.monodromy import floquet_margin
from pipeline.dynamics.newmark import solve_newmark
from pipeline.dynamics.options import SolverOptions
from pipeline.dynamics.stability import check_stability


def _mathieu(zeta: float, eps: float):
    """x″ + 2ζx′ + (1 + ε cos Ωt)x = 0 as a one-DoF 'mesh' (D = [1], k̄ = 1)."""
    system = linear_system([[1.0]], [[1.0]], [[2.0 * zeta]], [[1.0]], [1.0])
    return system, modal_reduction(system), [MeshExcitation([1.0], [1.0, eps], [0.0])]


def _edges(system, basis, meshes, inside: float, lo: float, hi: float, scale: float = 1.0):
    """Tongue edges (in units of ``scale`` Hz) of the Magnus monodromy around ``inside``:
    roots of max|μ| − 1 − 1e-7 (undamped: |μ| = 1 to round-off outside the tongue)."""
    def excess(x):
        fm = floquet_margin(basis, meshes, system.mesh_vectors, x * scale)
        return fm.multiplier[0] - 1.0 - 1e-7

    assert excess(inside) > 0
    return (brentq(excess, lo, inside, xtol=1e-7), brentq(excess, inside, hi, xtol=1e-7))


def _series_root(curve, eps: float, guess: float) -> float:
    """Ω where a = 4/Ω² meets the Mathieu characteristic curve a(q), q = 2ε/Ω²."""
    return brentq(lambda om: 4.0 / om**2 - curve(2.0 * eps / om**2), 0.8 * guess, 1.2 * guess)


@pytest.mark.parametrize("zeta, eps, tongue", [(0.0, 0.2, 1), (0.02, 0.2, 1), (0.0, 0.4, 2)])
def test_mathieu_tongues_by_the_monodromy(zeta, eps, tongue):
    """Reference: closed forms. With τ = Ωt/2 the undamped equation is Mathieu's
    y″ + (a − 2q cos 2τ) y = 0 with a = 4/Ω², |q| = 2ε/Ω²; its transition curves
    (Abramowitz & Stegun 20.2.25) a₁,b₁ = 1 ± q − q²/8 ∓ q³/64 − q⁴/1536 (first tongue,
    Ω ≈ 2) and b₂ = 4 − q²/12 + 5q⁴/13824, a₂ = 4 + 5q²/12 − 763q⁴/13824 (second tongue,
    Ω ≈ 1, width ∝ ε²). Damped first tongue, first-order averaging:
    Ω = 2[1 ∓ √((ε/4)² − ζ²)]. The series are within 0.1 % of converged Floquet values for
    these ε; edges of the Magnus monodromy within 1 %."""
    system, basis, meshes = _mathieu(zeta, eps)
    if tongue == 1 and zeta == 0.0:
        ref = (_series_root(lambda q: 1 + q - q**2 / 8 - q**3 / 64 - q**4 / 1536, eps, 1.9),
               _series_root(lambda q: 1 - q - q**2 / 8 + q**3 / 64 - q**4 / 1536, eps, 2.1))
    elif tongue == 1:
        w = np.sqrt((eps / 4) ** 2 - zeta**2)
        ref = (2 * (1 - w), 2 * (1 + w))
    else:
        ref = (_series_root(lambda q: 4 + 5 * q**2 / 12 - 763 * q**4 / 13824, eps, 0.97),
               _series_root(lambda q: 4 - q**2 / 12 + 5 * q**4 / 13824, eps, 1.0))
    centre = 0.5 * (ref[0] + ref[1])
    width = ref[1] - ref[0]
    lo, hi = _edges(system, basis, meshes, centre, ref[0] - 0.5 * width, ref[1] + 0.5 * width,
                    1.0 / (2 * np.pi))
    assert abs(lo / ref[0] - 1) < 1e-2 and abs(hi / ref[1] - 1) < 1e-2, (lo, hi, ref)
    # the first-order screen sees the first tongue only: the second needs ε², not ε_2
    flags, _ = stability_screen(basis, meshes, np.array([centre]) / (2 * np.pi))
    assert flags[0] == (tongue == 1)


R1, R2, I1, I2, K = 0.03, 0.06, 2e-3, 1.6e-2, 1e8   # m, m, kg·m², kg·m², N/m


def _pair(zeta: float = 0.004, eps: float = 0.4):
    """Spur pair in torsion: I₁θ₁″ + r₁F = 0, I₂θ₂″ + r₂F = 0, F = c δ′ + k(t) δ,
    δ = r₁θ₁ + r₂θ₂, k(t) = k̄(1 + ε sin ωt) (pure sine: K₁ = −iεk̄), c = 2ζ√(k̄ m_eq),
    1/m_eq = r₁²/I₁ + r₂²/I₂. One elastic mode, ρ = 1, f_n = √(k̄/m_eq)/2π."""
    d = np.array([[R1, R2]])
    meq = 1.0 / (R1**2 / I1 + R2**2 / I2)
    c = 2 * zeta * np.sqrt(K * meq)
    system = linear_system(np.diag([I1, I2]), K * d.T @ d, c * d.T @ d, d, [K])
    meshes = [MeshExcitation(d[0], [K, -1j * eps * K], [1e3 / K, 1e-6])]
    return system, meshes, np.sqrt(K / meq) / (2 * np.pi), c


def _dop853_pair(fe: float, eps: float, c: float) -> float:
    """Independent reference: DOP853 monodromy (rtol 1e-11) of the physical 2-DoF equations
    over one mesh period; the two multipliers of the rigid rotation (= 1) are dropped."""
    d = np.array([R1, R2])
    minv = np.array([1.0 / I1, 1.0 / I2])

    def rhs(t, z):
        y = z.reshape(4, 4)
        q, v = y[:2], y[2:]
        f = c * (d @ v) + K * (1 + eps * np.sin(2 * np.pi * fe * t)) * (d @ q)
        return np.concatenate([v, -(minv * d)[:, None] * f[None]]).ravel()

    sol = solve_ivp(rhs, (0.0, 1.0 / fe), np.eye(4).ravel(), method="DOP853", rtol=1e-11,
                    atol=1e-13)
    mu = np.linalg.eigvals(sol.y[:, -1].reshape(4, 4))
    elastic = mu[np.argsort(np.abs(mu - 1.0))[2:]]
    return float(np.abs(elastic).max())


def test_two_dof_pair_second_order_tongue():
    """Reference: independent DOP853 monodromy of the physical equations (rtol 1e-11). The
    pair with ε = 0.4, ζ = 0.004 is unstable for fe/f_n ∈ [0.968, 1.006] (second-order
    tongue): the Magnus edges are within 1 % of those values and within 0.3 % of DOP853
    (DOP853 unstable 0.3 % inside each edge, stable 0.3 % outside). The first-order screen
    flags nothing there; the harmonic balance now reports the speed unstable (margin > 0,
    NaN amplitudes) and fe/f_n = 0.80 stable (margin ≈ −ζ ω_n/ω_e)."""
    system, meshes, fn, c = _pair()
    basis = modal_reduction(system)
    lo, hi = _edges(system, basis, meshes, 0.985, 0.94, 1.03, fn)
    assert abs(lo / 0.968 - 1) < 1e-2 and abs(hi / 1.006 - 1) < 1e-2, (lo, hi)
    for x, unstable in ((lo * 1.003, True), (hi * 0.997, True), (lo * 0.997, False),
                        (hi * 1.003, False)):
        assert (_dop853_pair(x * fn, 0.4, c) > 1 + 1e-6) == unstable, x
    fe = np.array([0.80, 0.985]) * fn
    assert not stability_screen(basis, meshes, fe)[0].any()
    r = solve_harmonic_balance(system, meshes, fe, options=SolverOptions(harmonics=8))
    np.testing.assert_array_equal(r.stable, [True, False])
    assert "Floquet" in r.stability_reason[1]
    assert np.isnan(r.dte[1]).all() and np.isfinite(r.dte[0]).all()
    assert r.stability_margin[1] > 0
    np.testing.assert_allclose(r.stability_margin[0], -0.004 / 0.80, rtol=2e-2)


SHAFT_ZETA = 0.01


def _near_pair():
    """The pair plus a load inertia I₃ = 0.2 kg·m² on a shaft k_s = 1.35e5 N·m/rad behind the
    wheel: one mesh mode with ρ ≈ 0.95 (1337 Hz, ζ ≈ 0.005), a shaft mode (391 Hz, ρ ≈ 0.05);
    mesh and shaft damping ratios 0.004 and 0.01 (of their own elements)."""
    d = np.array([[R1, R2, 0.0]])
    i3, ks = 0.2, 1.35e5
    shaft = np.array([[0, 0, 0], [0, 1, -1], [0, -1, 1]], float)
    meq = 1.0 / (R1**2 / I1 + R2**2 / I2)
    c = (2 * 0.004 * np.sqrt(K * meq) * d.T @ d
         + 2 * SHAFT_ZETA * np.sqrt(ks * I2 * i3 / (I2 + i3)) * shaft)
    system = linear_system(np.diag([I1, I2, i3]), K * d.T @ d + ks * shaft, c, d, [K])
    return system, [MeshExcitation(d[0], [K, -0.4j * K], [1e3 / K, 1e-6])]


def test_newmark_flags_growth():
    """Reference: the periodic steady state by the harmonic balance (N = 8). Near-2-DoF pair
    (mesh mode ρ ≈ 0.95, ε = 0.4, mesh damping 0.004), Newmark with its own checks only
    (stability="none"): at fe/f_n = 0.985 (inside the second-order tongue) the common periods
    do not repeat and the change grows: stable False, the reason, NaN lines (it returned a
    diverged integration as a steady state before); at fe/f_n = 0.80 it is periodic and its
    DTE lines 0–1 match the harmonic balance within 1 % (48 steps per period; measured 0.6 %,
    the O(Δt²) period error of the average-acceleration rule near the resonance)."""
    system, meshes = _near_pair()
    basis = modal_reduction(system)
    j = int(np.argmax(basis.energy_ratio[:, 0]))
    assert 0.94 < basis.energy_ratio[j, 0] < 0.96
    fn = basis.frequencies[j]
    tau = 1.0 / (0.5 * np.diag(basis.damping_matrix)).min()     # slowest free decay [s]
    bad = solve_newmark(system, meshes, 0.985 * fn, options=SolverOptions(steps_per_period=32),
                        stability="none", transient=2 * tau)
    assert not bad.stable[0] and "parametric growth" in bad.stability_reason[0]
    assert np.isnan(bad.dte).all()
    good = solve_newmark(system, meshes, 0.80 * fn,
                         options=SolverOptions(harmonics=2, steps_per_period=48), stability="none",
                         transient=5 * tau)
    assert good.stable[0] and good.diagnostics["period_change"][0] < 5e-2
    ref = solve_harmonic_balance(system, meshes, 0.80 * fn, options=SolverOptions(harmonics=8))
    assert ref.stable[0]
    np.testing.assert_allclose(np.abs(good.dte[0, 0, :2]), np.abs(ref.dte[0, 0, :2]), rtol=1e-2)


def _gyro_system():
    """Four DoF (two 'shafts' x, y), non-proportional damping, gyroscopic G per shaft, two
    meshes; mass-normalised mode frequencies ≈ 0.1–0.4 Hz scale (unit masses)."""
    m = np.diag([1.0, 1.0, 2.0, 2.0])
    k = np.array([[6.0, 1.0, -2.0, 0.0], [1.0, 5.0, 0.0, -1.0], [-2.0, 0.0, 9.0, 1.5],
                  [0.0, -1.0, 1.5, 8.0]])
    c = np.diag([0.02, 0.05, 0.01, 0.03]) + 0.01 * np.ones((4, 4))
    d = np.array([[1.0, 0.5, -1.0, 0.3], [0.0, 1.0, 0.4, -0.8]])
    kbar = np.array([1.5, 1.0])
    g = {"a": np.array([[0, 0.4, 0, 0], [-0.4, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]),
         "b": np.array([[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1.0], [0, 0, -1.0, 0]])}
    system = linear_system(m, k + d.T @ np.diag(kbar) @ d, c, d, kbar, g)
    meshes = [MeshExcitation(d[0], [1.5, 0.5, 0.2j, 0.05], [0.0]),
              MeshExcitation(d[1], [1.0, -0.3j, 0.1], [0.0])]
    return system, meshes


def test_magnus_monodromy_against_dop853():
    """Reference: DOP853 monodromy of the same modal equations (floquet_multipliers, rtol
    1e-11). Four DoF, dense modal damping, gyroscopic terms at shaft speeds (1.5, −2) rad/s,
    two meshes with fe₂/fe₁ = 2/3 (common period 3/fe₁), all modes, no residual: max|μ| agrees
    within 1e-5 with the default steps (measured 7e-6 at the most unstable speed) and within
    2e-7 with 3× more steps (measured 9e-8: fourth order), at speeds through stable and
    unstable regions (both kinds present)."""
    system, meshes = _gyro_system()
    basis = modal_reduction(system)
    assert basis.damping_matrix is not None
    fe1 = np.array([0.30, 0.519, 0.64, 0.764])   # Hz: stable, tongue, stable, tongue
    fe = np.stack([fe1, fe1 * 2 / 3], axis=1)
    speeds = {"a": np.full(4, 1.5), "b": np.full(4, -2.0)}
    fm = floquet_margin(basis, meshes, system.mesh_vectors, fe, speeds,
                        modes=np.arange(basis.n_modes), residual=False)
    ref = np.array([np.abs(floquet_multipliers(basis, meshes, fe[i], None,
                                               {"a": 1.5, "b": -2.0})).max()
                    for i in range(fe.shape[0])])
    np.testing.assert_allclose(fm.multiplier, ref, rtol=1e-5)
    fine = floquet_margin(basis, meshes, system.mesh_vectors, fe, speeds,
                          modes=np.arange(basis.n_modes), residual=False, min_steps=96)
    np.testing.assert_allclose(fine.multiplier, ref, rtol=2e-7)
    assert (ref > 1 + 1e-6).any() and (ref < 1).any(), ref
    np.testing.assert_allclose(fm.period, 3 / fe1, rtol=1e-12)
    chk = check_stability(basis, meshes, fe, shaft_speeds=speeds)
    np.testing.assert_array_equal(chk.unstable, ref > 1 + 1e-6)
    # the margin depends on the shaft speed through the gyroscopic terms
    still = floquet_margin(basis, meshes, system.mesh_vectors, fe,
                           modes=np.arange(basis.n_modes), residual=False)
    assert np.abs(still.growth_rate - fm.growth_rate).max() > 1e-3


def test_expm_stack_is_scipy_expm_bit_for_bit():
    """Second method, bitwise: the monodromy's exponentials of a stack (scipy's Padé kernels
    called per matrix) equal :func:`scipy.linalg.expm` exactly, for full matrices of small and
    large norm (degrees 3…13, with squarings) and a triangular one (scipy's special case)."""
    import scipy.linalg as sla

    from pipeline.dynamics.monodromy import expm_stack

    rng = np.random.default_rng(3)
    a = rng.standard_normal((40, 2, 3, 8, 8))
    a *= np.logspace(-4, 2, 40)[:, None, None, None, None] / 8
    a[7, 1, 2] = np.triu(a[7, 1, 2])
    assert np.array_equal(expm_stack(a), sla.expm(a))


def test_monodromy_step_error_control_refines_to_dop853():
    """Second method (DOP853 monodromy, rtol 1e-11) and an invariant of the error control:
    started from far too few steps (4 per fastest-mesh period), the step doubling refines each
    group until |g_n − g_{n/2}| meets max(rtol |g|, atol), and the accepted growth rates then
    agree with DOP853's within 10 × that tolerance (the estimate is conservative by ≈ 15 for a
    fourth-order method); with no refinement allowed the same start is reported unconverged,
    never silently returned. System: 4 DoF, dense damping, gyroscopic terms, two meshes with
    fe₂/fe₁ = 2/3, speeds through stable and unstable regions."""
    system, meshes = _gyro_system()
    basis = modal_reduction(system)
    fe1 = np.array([0.30, 0.519, 0.64, 0.764])
    fe = np.stack([fe1, fe1 * 2 / 3], axis=1)
    speeds = {"a": np.full(4, 1.5), "b": np.full(4, -2.0)}
    common = dict(modes=np.arange(basis.n_modes), residual=False, min_steps=4,
                  steps_per_cycle=0.0, steps_per_harmonic=0.0)
    rtol, atol = 1e-4, 1e-8
    fm = floquet_margin(basis, meshes, system.mesh_vectors, fe, speeds, rtol=rtol, atol=atol,
                        refinements=8, **common)
    ref = np.array([np.abs(floquet_multipliers(basis, meshes, fe[i], None,
                                               {"a": 1.5, "b": -2.0})).max()
                    for i in range(fe.shape[0])])
    g_ref = np.log(ref) / (2.0 * np.pi * fe1 * fm.period)
    assert fm.converged.all()
    assert (fm.steps > 3 * 4).all(), fm.steps               # refined from 3 periods × 4 steps
    assert (fm.error <= np.maximum(rtol * np.abs(fm.growth_rate), atol)).all()
    np.testing.assert_allclose(fm.growth_rate, g_ref,
                               atol=10 * np.maximum(rtol * np.abs(g_ref), atol).max())
    stuck = floquet_margin(basis, meshes, system.mesh_vectors, fe, speeds, rtol=rtol,
                           atol=atol, refinements=0, **common)
    assert not stuck.converged.all()
    assert (stuck.error > 0).any()
    np.testing.assert_array_equal(stuck.steps, 12)


def test_fluctuation_bound_bounds_every_harmonic():
    """Closed form and invariant: for a square-wave stiffness (±a with a = 1, lines K_h =
    4a/(π h) at odd h, 63 lines) the bound is 2 × the peak of the truncated series,
    2 × (2/π) Si(π) a = 2 × 1.17898 a (Gibbs), below the sum of the lines (3.46 a); for a
    pure sine it is the amplitude itself; it is never below any single line (random spectra,
    tolerance round-off)."""
    from pipeline.dynamics.monodromy import fluctuation_bound

    h = np.arange(1, 64)
    square = np.concatenate([[10.0], np.where(h % 2 == 1, 4.0 / (np.pi * h), 0.0) * -1j])
    bound = fluctuation_bound(square)
    assert bound < np.abs(square[1:]).sum()
    np.testing.assert_allclose(bound, 2.0 * 1.17898, rtol=5e-3)
    np.testing.assert_allclose(fluctuation_bound(np.array([1.0, 0.3j])), 0.3, rtol=1e-12)
    rng = np.random.default_rng(5)
    for _ in range(20):
        lines = rng.standard_normal(12) + 1j * rng.standard_normal(12)
        assert fluctuation_bound(lines) >= np.abs(lines[1:]).max() * (1 - 1e-12)
