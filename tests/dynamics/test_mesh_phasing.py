"""Mesh phasing (pinion clocking) on an idler: two identical meshes in phase and in
anti-phase, against the closed form of the net force on the idler."""

from __future__ import annotations

import numpy as np

from pipeline.dynamics import MeshExcitation, OutputOperator, linear_system, solve_harmonic_balance
from pipeline.dynamics.model import clocked
from pipeline.dynamics.options import SolverOptions

Z_IDLER = 37          # idler teeth: both meshes run at fe = 37 × the idler speed
R = 0.06              # idler base radius [m]
MASS, INERTIA = 4.0, 0.01          # idler mass [kg] and polar inertia [kg·m²]
K_BEARING = 3e8                     # idler bearing stiffness along the lines of action [N/m]
K_MESH = 5e8                        # mean mesh stiffness of each mesh [N/m]
C_Y, C_T = 800.0, 4.0               # damping of y [N·s/m] and θ [N·m·s/rad]


def idler():
    """Idler between two gears clamped in rotation (a very stiff drive and load), meshes on
    opposite sides (lines of action at 180°, both along y): q = (y, θ), D_a = [1, −R],
    D_b = [1, R]. The mesh forces push the idler the same way (the idler carries twice the
    tooth load) and load it in torsion in opposite senses. K = diag(2k̄ + k_B, 2k̄R²)."""
    d = np.array([[1.0, -R], [1.0, R]])
    k = K_MESH * d.T @ d + np.diag([K_BEARING, 0.0])
    system = linear_system(np.diag([MASS, INERTIA]), k, np.diag([C_Y, C_T]), d,
                           [K_MESH, K_MESH])
    bearing = OutputOperator("bearing", np.array([[K_BEARING, 0.0]]), np.array([[C_Y, 0.0]]))
    return system, d, bearing


def test_in_phase_and_anti_phase_idler_closed_form():
    """Reference: closed form of the linear time-invariant idler (constant stiffness, STE
    line s at mesh order 1 on both meshes, mesh b's pinion clocked by φ): the y equation is
    (2k̄ + k_B − ω²m + iωc_y) y₁ = k̄ (s + s e^{i z φ}), so the idler bearing line is

        F₁(φ) = (k_B + iωc_y) k̄ s (1 + e^{i z φ}) / (2k̄ + k_B − ω²m + iωc_y):

    in phase (φ = 0 or one tooth, 2π/z) F₁ = 2 (k_B + iωc_y) k̄ s / (…); in anti-phase
    (φ = π/z, half a tooth) the net force on the idler cancels, F₁ = 0; the mesh order 2 line
    carries 1 + e^{2 i z φ} (equal in phase and in anti-phase). Tolerance 1e-10 of the
    in-phase line."""
    system, d, bearing = idler()
    s1, s2 = 2e-6 * np.exp(0.4j), 0.5e-6
    base = [MeshExcitation(d[m], [K_MESH], [1e-5, s1, s2]) for m in range(2)]
    fe = np.array([[900.0, 900.0], [1400.0, 1400.0]])
    om = 2 * np.pi * fe[:, 0]
    den = 2 * K_MESH + K_BEARING - om**2 * MASS + 1j * om * C_Y
    closed, solved = {}, {}
    for phi in (0.0, 0.3 / Z_IDLER, np.pi / Z_IDLER, 2 * np.pi / Z_IDLER):
        meshes = [base[0], clocked(base[1], phi, Z_IDLER)]
        r = solve_harmonic_balance(system, meshes, fe, [bearing], SolverOptions(harmonics=3),
                                   stability="none")
        f1 = solved[phi] = r.outputs["bearing"][:, 0, r.line([1, 0])]
        closed[phi] = ((K_BEARING + 1j * om * C_Y) * K_MESH * s1
                       * (1 + np.exp(1j * Z_IDLER * phi)) / den)
        ref = 2 * np.abs((K_BEARING + 1j * om * C_Y) * K_MESH * s1 / den)
        np.testing.assert_allclose(f1, closed[phi], rtol=0, atol=1e-10 * ref.max())
        f2 = r.outputs["bearing"][:, 0, r.line([2, 0])]
        om2 = 2 * om
        ref2 = ((K_BEARING + 2j * om * C_Y) * K_MESH * s2 * (1 + np.exp(2j * Z_IDLER * phi))
                / (2 * K_MESH + K_BEARING - om2**2 * MASS + 1j * om2 * C_Y))
        np.testing.assert_allclose(f2, ref2, rtol=0, atol=1e-10 * np.abs(ref2).max())
    # anti-phase: the net mesh-force line on the idler cancels; one tooth = in phase
    assert np.all(np.abs(solved[np.pi / Z_IDLER]) <= 1e-10 * np.abs(solved[0.0]))
    np.testing.assert_allclose(solved[2 * np.pi / Z_IDLER], solved[0.0], rtol=1e-10)


def test_anti_phase_idler_cancels_odd_orders_with_parametric_stiffness():
    """Reference: symmetry (closed form of the cancellation). With mesh b clocked by half a
    tooth, k_b(t) = k_a(t + T/2) and δ_b(t) = δ_a(t + T/2); the model is symmetric under
    θ → −θ, which swaps D_a and D_b, so q̃(t) = (y, −θ)(t + T/2) is the periodic solution
    again and y(t + T/2) = y(t): the net force on the idler has no line at odd mesh orders
    (to 1e-10 of the in-phase line), while in phase θ ≡ 0 and the odd lines are large. The
    parametric stiffness (10 %, 3 % at orders 1, 2) couples y and θ in anti-phase only."""
    system, d, bearing = idler()
    k_lines = K_MESH * np.array([1.0, 0.10 * np.exp(0.2j), 0.03 * np.exp(-1.0j)])
    s_lines = np.array([1e-5, 2e-6 * np.exp(0.4j), 0.5e-6, 0.2e-6j])
    base = [MeshExcitation(d[m], k_lines, s_lines) for m in range(2)]
    fe = np.array([[700.0, 700.0], [1300.0, 1300.0], [2100.0, 2100.0]])
    out = {}
    for name, phi in (("in phase", 0.0), ("anti-phase", np.pi / Z_IDLER)):
        meshes = [base[0], clocked(base[1], phi, Z_IDLER)]
        r = solve_harmonic_balance(system, meshes, fe, [bearing], SolverOptions(harmonics=8),
                                   stability="none")
        out[name] = (r, r.outputs["bearing"][:, 0])
    r, anti = out["anti-phase"]
    _, inphase = out["in phase"]
    scale = np.abs(inphase[:, r.line([1, 0])]).max()
    for n in (1, 3, 5):
        assert scale > 0 and np.abs(anti[:, r.line([n, 0])]).max() <= 1e-10 * scale
    assert np.abs(anti[:, r.line([2, 0])]).min() > 1e-3 * scale      # even lines remain
    # the y-θ coupling is real: the anti-phase order-2 line differs from the in-phase one
    assert np.abs(anti[:, r.line([2, 0])] - inphase[:, r.line([2, 0])]).max() > 1e-3 * scale


def test_clocking_sign_convention():
    """Definition (config key meshes.<name>.clocking_deg): the clocked lines at t = 0 are the
    pinion-angle signal at θ₁ = φ, x(θ₁) = Re Σ X_i e^{i (i/P) z₁ θ₁}, for whole mesh orders
    (P = 1) and for lines over one pinion revolution (P = z₁); exact to round-off."""
    z = 9
    rng = np.random.default_rng(3)
    for periods in (1, z):
        lines = np.concatenate([[1.0], rng.normal(size=20) + 1j * rng.normal(size=20)])
        me = MeshExcitation([1.0], np.abs(lines) + 2.0 * np.eye(1, 21)[0] * 10, lines,
                            mesh_periods=periods)
        phi = 0.37
        c = clocked(me, phi, z)
        i = np.arange(21)
        signal = np.real(np.sum(me.ste_lines * np.exp(1j * (i / periods) * z * phi)))
        assert abs(np.real(np.sum(c.ste_lines)) - signal) < 1e-12 * np.abs(lines).sum()
        assert c.load() == me.load() or abs(c.load() - me.load()) < 1e-12 * abs(me.load())
