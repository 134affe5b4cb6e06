"""Shaft-order lines (sidebands n·fe ± j·f_shaft) on the harmonic-balance lattice: a single
mesh with a once-per-revolution pitch error against the Newmark time integration, the
reduction to the plain mesh lattice at J = 0, and two meshes with a shaft dimension against
an independent single-frequency harmonic balance at the common fundamental."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from pipeline.dynamics import (
    MeshExcitation,
    displacement_output,
    linear_system,
    solve_harmonic_balance,
)
from pipeline.dynamics.lattice import frequency_weights
from pipeline.dynamics.newmark import solve_newmark
from pipeline.dynamics.options import SolverOptions
from pipeline.dynamics.placement import split_order, two_sided_shaft

Z = 8          # pinion teeth: the excitation spans Z mesh periods (one pinion revolution)


def pitch_error_oscillator():
    """x″ + 0.1x′ + k(t)x = k(t)s(t) (D = [1], k̄ = 1, natural frequency 1 rad/s) with
    lines over one pinion revolution of z₁ = 8 teeth (index i = shaft order, mesh order i/8):
    k = 1 + 0.15 at mesh order 1 and 0.02 sidebands at 1 ± 1/8; s = 1 + 0.1 at order 1, a
    once-per-revolution 0.05 (runout / accumulated pitch error) and 0.01 sidebands."""
    k = np.zeros(2 * Z + 2, complex)
    s = np.zeros(2 * Z + 2, complex)
    k[0], k[Z], k[Z - 1], k[Z + 1] = 1.0, 0.15, 0.02 * np.exp(0.3j), 0.02 * np.exp(-0.5j)
    s[0], s[Z], s[1], s[Z - 1], s[Z + 1] = 1.0, 0.1, 0.05 * np.exp(0.7j), 0.01, 0.01j
    system = linear_system([[1.0]], [[1.0]], [[0.1]], [[1.0]], [1.0])
    return system, [MeshExcitation([1.0], k, s, mesh_periods=Z, shaft="pinion")]


def test_single_mesh_pitch_error_against_newmark():
    """Reference: Newmark average acceleration (independent time integration of the same
    equation with the full excitation), 200/400 steps per mesh period Richardson-extrapolated,
    15 time constants of transient. Lattice N = 8, J = 3 (lines at k·fe + j·f_pinion). The mesh
    frequency 0.9 rad/s puts the upper sideband fe + f_pinion (1.0125 rad/s) on the
    resonance. Every sideband and harmonic line above 1e-4 of the largest agrees within 1 %
    (observed ≤ 1e-5)."""
    system, meshes = pitch_error_oscillator()
    fe = np.array([0.9 / (2 * np.pi)])
    out = [displacement_output("x", [0], 1)]
    hb = solve_harmonic_balance(system, meshes, fe, out,
                                SolverOptions(harmonics=8, shaft_harmonics=3))
    nm = solve_newmark(system, meshes, fe, out,
                       SolverOptions(harmonics=8, shaft_harmonics=3, richardson=True),
                       transient_time_constants=15)
    assert hb.shafts == ("pinion",) and hb.shaft_orders.shape == (hb.n_line, 1)
    # fe ± f_pinion, 2·fe ± f_pinion and f_pinion are reported with their shaft orders
    for k, j in ((1, 1), (1, -1), (2, 1), (2, -1), (0, 1), (1, 2)):
        i = hb.line([k], [j])
        assert hb.mesh_orders[i, 0] == k and hb.shaft_orders[i, 0] == j
        np.testing.assert_allclose(hb.frequencies[0, i], (k + j / Z) * fe[0], rtol=1e-12)
    x = hb.outputs["x"][0, 0]
    ref = nm.outputs["x"][0, 0]
    big = np.abs(ref).max()
    checked = 0
    for i, mem in enumerate(hb.line_members):
        j = nm.line(mem[0])
        if abs(ref[j]) > 1e-4 * big:
            assert abs(x[i] - ref[j]) <= 0.01 * abs(ref[j]), (mem[0], x[i], ref[j])
            checked += 1
    assert checked >= 10
    # the sideband on the resonance is large: ~2 × the direct once-per-rev line
    assert abs(x[hb.line([1], [1])]) > abs(x[hb.line([0], [1])])


def test_zero_shaft_harmonics_is_the_mesh_lattice():
    """Reduction (identity of the formulation): with J = 0 the lattice has no shaft
    dimension and the result equals, to 1e-12, the plain mesh lattice of the whole-order lines
    only (P = 1); with P > 1 but no fractional line, J = 3 adds no dimension either."""
    system, meshes = pitch_error_oscillator()
    me = meshes[0]
    # the mean load W = mean of k δ_s keeps the products of the sideband lines
    whole = MeshExcitation([1.0], me.whole_order_lines(), me.whole_order_lines(me.ste_lines),
                           mean_load=me.load())
    fe = np.array([0.12, 0.15, 0.2])
    out = [displacement_output("x", [0], 1)]
    a = solve_harmonic_balance(system, meshes, fe, out,
                               SolverOptions(harmonics=6, shaft_harmonics=0))
    b = solve_harmonic_balance(system, [whole], fe, out, SolverOptions(harmonics=6))
    assert a.shafts == () and a.diagnostics["lattice_points"] == 13
    np.testing.assert_array_equal(a.mesh_orders, b.mesh_orders)
    np.testing.assert_allclose(a.outputs["x"], b.outputs["x"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(a.mesh_force, b.mesh_force, rtol=0, atol=1e-12)
    spread = MeshExcitation([1.0], np.kron(whole.stiffness_lines, np.eye(1, Z)[0])[:-Z + 1],
                            np.kron(whole.ste_lines, np.eye(1, Z)[0])[:-Z + 1],
                            mesh_periods=Z, shaft="pinion")
    c = solve_harmonic_balance(system, [spread], fe, out,
                               SolverOptions(harmonics=6, shaft_harmonics=3))
    assert c.shafts == ()
    np.testing.assert_allclose(c.outputs["x"], b.outputs["x"], rtol=0, atol=1e-12)


def test_split_order_and_weights():
    """Placement arithmetic: i = n·P + j with |j| ≤ P/2, mirrored for i < 0; integer
    dimension frequencies of the default study's train in units of its common fundamental:
    fe1 = 31 f_input = 65 f_inter, fe2 = 23 f_inter (tooth counts 31/65 and 23/71) give
    f0 = f_input/65 = f_inter/31, not f_inter (65/31 is not an integer)."""
    n, j = split_order(np.array([0, 1, 4, 5, 8, 9, 12, 13, -9, -13]), 8)
    np.testing.assert_array_equal(n, [0, 0, 1, 1, 1, 1, 2, 2, -1, -2])
    np.testing.assert_array_equal(j, [0, 1, -4, -3, 0, 1, -4, -3, -1, 3])
    i, c = two_sided_shaft(np.array([2.0, 1.0 + 1j]))
    np.testing.assert_array_equal(i, [-1, 0, 1])
    np.testing.assert_allclose(c, [0.5 - 0.5j, 2.0, 0.5 + 0.5j])
    fe2 = 23.0 / 65.0                       # fe2 / fe1
    w = frequency_weights([1.0, fe2, 1.0 / 31.0, 1.0 / 65.0])
    np.testing.assert_array_equal(w, [2015, 713, 65, 31])


# ---- two meshes with a shaft dimension against a base-frequency harmonic balance --------

INERTIA = np.array([0.01, 0.05, 0.2])         # kg·m²
D = np.array([[0.03, 0.075, 0.0],             # mesh 1: gear 1 (10 teeth) – gear 2a (25 teeth)
              [0.0, 0.03, 0.09]])             # mesh 2: gear 2b (10 teeth) – gear 3 (30 teeth)
K_MESH = np.array([1e8, 2e8])                 # N/m
ZETA = 0.03
P2 = 10                                       # mesh 2 lines over one middle-shaft revolution


def toy_with_runout():
    """3-inertia torsional train (one rigid kinematic mode, 3 % modal damping as a physical
    C); mesh 2's pinion (gear 2b, 10 teeth, middle shaft) has runout and pitch errors: lines
    at middle-shaft orders i (mesh order i/10). fe1 = 25 f_mid, fe2 = 10 f_mid."""
    m = np.diag(INERTIA)
    k = (K_MESH[:, None, None] * np.einsum("mi,mj->mij", D, D)).sum(axis=0)
    lam, phi = sla.eigh(k, m)
    lam, phi = lam[1:], phi[:, 1:]
    c = m @ phi @ np.diag(2 * ZETA * np.sqrt(lam)) @ phi.T @ m
    system = linear_system(m, k, c, D, K_MESH)
    k2 = np.zeros(2 * P2 + 1, complex)
    s2 = np.zeros(2 * P2 + 1, complex)
    k2[[0, P2 - 1, P2, P2 + 1]] = K_MESH[1] * np.array([1.0, 0.01, 0.08 * np.exp(-0.3j),
                                                        0.012 * np.exp(0.5j)])
    s2[[0, 1, 2, P2 - 1, P2, P2 + 1, 2 * P2]] = [1.5e-5, 2e-6 * np.exp(0.4j), 0.3e-6,
                                                 0.1e-6, 0.8e-6 * np.exp(-0.7j), 0.1e-6j,
                                                 0.2e-6]
    meshes = [
        MeshExcitation(D[0], K_MESH[0] * np.array([1.0, 0.1, 0.03 * np.exp(0.4j)]),
                       [2e-5, 1e-6 * np.exp(0.2j), 0.3e-6 * np.exp(1.1j)]),
        MeshExcitation(D[1], k2, s2, mesh_periods=P2, shaft="middle"),
    ]
    return system, meshes, np.sqrt(lam) / (2 * np.pi)


def base_hbm(system, meshes, f_base, steps, n_base):
    """Independent dense harmonic balance on all DoFs at the base frequency f_base, orders
    −n_base…n_base; mesh m's line i at base order i·steps[m]. One-sided DTE lines."""
    wb = 2 * np.pi * f_base
    n_dof = 3
    size = 2 * n_base + 1
    a = np.zeros((size * n_dof, size * n_dof), complex)
    rhs = np.zeros(size * n_dof, complex)
    m, k, c = (system.mass.toarray(), system.stiffness.toarray(), system.damping.toarray())
    for i, n in enumerate(range(-n_base, n_base + 1)):
        w = n * wb
        a[i * 3:i * 3 + 3, i * 3:i * 3 + 3] += k - w**2 * m + 1j * w * c
    for me, r in zip(meshes, steps, strict=True):
        ig, g = two_sided_shaft(me.stiffness_lines)
        g = g.copy()
        g[ig == 0] = 0.0
        i_s, s = two_sided_shaft(me.ste_lines)
        e = np.convolve(two_sided_shaft(me.stiffness_lines)[1], s)
        ie = np.arange(e.size) - e.size // 2
        dd = np.outer(me.vector, me.vector)
        for row, n in enumerate(range(-n_base, n_base + 1)):
            for j, gv in zip(ig, g, strict=True):
                src = n - j * r
                if abs(src) <= n_base and gv != 0:
                    col = (src + n_base) * 3
                    a[row * 3:row * 3 + 3, col:col + 3] += gv * dd
            if n % r == 0 and abs(n // r) <= ie.max():
                rhs[row * 3:row * 3 + 3] += e[n // r + e.size // 2] * me.vector
    phi = np.array([1.0, -D[0, 0] / D[0, 1], D[0, 0] * D[1, 1] / (D[0, 1] * D[1, 2])])
    mp = m @ phi                      # rigid mode: M φ φᵀ M regularises the n = 0 block
    i0 = n_base * 3
    a[i0:i0 + 3, i0:i0 + 3] += np.outer(mp, mp)
    x = np.linalg.solve(a, rhs).reshape(size, n_dof)
    lines = (x @ D.T)[n_base:].T.copy()
    lines[:, 1:] *= 2.0
    return lines


def test_two_meshes_with_a_shaft_dimension_against_base_frequency_hbm():
    """Reference: independent dense single-frequency harmonic balance at the common
    fundamental f0 = f_mid = fe1/25 = fe2/10 (coded in this test, 3 DoFs, 301 base
    harmonics; mesh 1 at 25n, mesh 2's shaft-order line i at i). Lattice N = 6, J = 3 on
    (k1, k2, j_mid): each physical frequency once (integer grouping in units of f0), the
    sideband fe2 + f_mid and its aliases in one line; every DTE line above 1e-4 of the largest
    agrees within 1e-5 of the largest (truncation of both methods)."""
    system, meshes, fn = toy_with_runout()
    fe1 = 0.6 * fn[0]
    r = solve_harmonic_balance(system, meshes, [fe1, 0.4 * fe1],
                               options=SolverOptions(harmonics=6, shaft_harmonics=3))
    assert r.shafts == ("middle",)
    f0 = fe1 / 25
    ref = base_hbm(system, meshes, f0, (25, 1), 300)
    n_line = np.rint(r.frequencies[0] / f0).astype(int)
    assert np.unique(n_line).size == n_line.size                 # summed exactly once
    np.testing.assert_allclose(r.frequencies[0], n_line * f0, rtol=1e-12)
    i = r.line([0, 1], [1])                                      # fe2 + f_mid = 11 f0
    assert n_line[i] == 11
    assert {tuple(k) for k in r.line_members[i]} >= {(0, 1, 1), (2, -4, 1), (-2, 6, 1)}
    for m in range(2):
        big = np.abs(ref[m]).max()
        keep = np.abs(ref[m, n_line]) > 1e-4 * big
        assert keep.sum() > 20
        err = np.abs(r.dte[0, m, keep] - ref[m, n_line[keep]]) / big
        assert err.max() < 1e-5, err.max()


def test_convergence_check_refines_the_shaft_orders():
    """Convergence control: N → 2N and J → J + 2 on the pitch-error oscillator; J = 1 leaves
    out the second-order sidebands (products of two 1/rev lines: 9e-5 of the largest line
    moves), J = 3 against J = 5 moves 5e-9: tolerance 1e-6."""
    from pipeline.dynamics import check_convergence

    system, meshes = pitch_error_oscillator()
    fe = np.array([0.9 / (2 * np.pi)])
    out = [displacement_output("x", [0], 1)]
    coarse = check_convergence(system, meshes, fe, out,
                               SolverOptions(harmonics=6, shaft_harmonics=1),
                               reference_basis=None, tolerance=1e-6)
    fine = check_convergence(system, meshes, fe, out,
                             SolverOptions(harmonics=6, shaft_harmonics=3),
                             reference_basis=None, tolerance=1e-6)
    assert not coarse.converged and fine.converged, (coarse.harmonics, fine.harmonics)
