"""Two meshes on a 3-inertia torsional toy (model B5, docs/validation.md §4): the
2-D lattice against an
independent single-frequency harmonic balance at the base frequency, coincident lines summed
exactly once, and the Newmark reference."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from pipeline.dynamics import (
    MeshExcitation,
    displacement_output,
    linear_system,
    modal_reduction,
    solve_harmonic_balance,
)
from pipeline.dynamics.newmark import solve_newmark
from pipeline.dynamics.options import SolverOptions
from pipeline.dynamics.reduced_problem import two_sided
from pipeline.dynamics.spectral import solve_spectral

INERTIA = np.array([0.01, 0.05, 0.2])         # kg·m²
D = np.array([[0.03, 0.075, 0.0],             # mesh 1: gear 1 (r 30 mm) – gear 2a (75 mm)
              [0.0, 0.03, 0.09]])             # mesh 2: gear 2b (30 mm) – gear 3 (90 mm)
K_MESH = np.array([1e8, 2e8])                 # N/m
ZETA = 0.03
# teeth 25 (gear 2a) and 10 (gear 2b) on the middle shaft: fe2/fe1 = 10/25 = 2/5, f_b = fe1/5
RATIO = 0.4


def toy():
    """3-DoF torsional system, one rigid kinematic mode, modal damping 3 % written as a
    physical C = M Φ diag(2ζω) Φᵀ M (so that the independent reference can use it)."""
    m = np.diag(INERTIA)
    k = (K_MESH[:, None, None] * np.einsum("mi,mj->mij", D, D)).sum(axis=0)
    lam, phi = sla.eigh(k, m)
    lam, phi = lam[1:], phi[:, 1:]
    c = m @ phi @ np.diag(2 * ZETA * np.sqrt(lam)) @ phi.T @ m
    system = linear_system(m, k, c, D, K_MESH)
    meshes = [
        MeshExcitation(D[0], K_MESH[0] * np.array([1.0, 0.1, 0.03 * np.exp(0.4j)]),
                       [2e-5, 1e-6 * np.exp(0.2j), 0.3e-6 * np.exp(1.1j)]),
        MeshExcitation(D[1], K_MESH[1] * np.array([1.0, 0.08 * np.exp(-0.3j)]),
                       [1.5e-5, 0.8e-6 * np.exp(-0.7j), 0.2e-6]),
    ]
    return system, meshes, np.sqrt(lam) / (2 * np.pi)


def base_frequency_hbm(system, meshes, fe1, n_base):
    """Independent dense harmonic balance on all DoFs at f_b = fe1/5 (orders n = −n_base…
    n_base; mesh 1 at 5n, mesh 2 at 2n); returns the one-sided DTE lines (n_mesh, n_base+1)."""
    orders = (5, 2)
    wb = 2 * np.pi * fe1 / 5
    n_dof = 3
    size = 2 * n_base + 1
    a = np.zeros((size * n_dof, size * n_dof), complex)
    rhs = np.zeros(size * n_dof, complex)
    m, k, c = (system.mass.toarray(), system.stiffness.toarray(), system.damping.toarray())
    for i, n in enumerate(range(-n_base, n_base + 1)):
        w = n * wb
        a[i * 3:i * 3 + 3, i * 3:i * 3 + 3] += k - w**2 * m + 1j * w * c
    for me, r in zip(meshes, orders, strict=True):
        nk = me.stiffness_lines.size - 1
        g = two_sided(me.stiffness_lines, nk)
        g[nk] = 0.0
        s = two_sided(me.ste_lines, me.ste_lines.size - 1)
        e = np.convolve(two_sided(me.stiffness_lines, nk), s)
        ne = (e.size - 1) // 2
        dd = np.outer(me.vector, me.vector)
        for i, n in enumerate(range(-n_base, n_base + 1)):
            for j in range(-nk, nk + 1):
                src = n - j * r
                if abs(src) <= n_base and g[j + nk] != 0:
                    a[i * 3:i * 3 + 3, (src + n_base) * 3:(src + n_base) * 3 + 3] += g[j + nk] * dd
            if n % r == 0 and abs(n // r) <= ne:
                rhs[i * 3:i * 3 + 3] += e[n // r + ne] * me.vector
    # rigid kinematic mode φ at n = 0: the exact solution is M-orthogonal to it (the forcing
    # does no work on it), so adding M φ φᵀ M to the n = 0 block leaves it unchanged and makes
    # the reference matrix regular
    phi = np.array([1.0, -D[0, 0] / D[0, 1], D[0, 0] * D[1, 1] / (D[0, 1] * D[1, 2])])
    mp = m @ phi
    i0 = n_base * 3
    a[i0:i0 + 3, i0:i0 + 3] += np.outer(mp, mp)
    x = np.linalg.solve(a, rhs).reshape(size, n_dof)
    y = x @ D.T                                                    # (size, n_mesh)
    lines = y[n_base:].T.copy()
    lines[:, 1:] *= 2.0
    return lines


def test_lattice_against_base_frequency_hbm():
    """Reference: independent dense single-frequency HBM at the base frequency f_b = fe1/5
    (model B5, docs/validation.md §4; 81 base harmonics, 3 DoFs, coded in this test). Lattice N = 8
    (289 points, many commensurate collisions): every line above 1e-4 of the largest agrees within
    1e-6 relative of the largest line, both DTEs; each physical frequency appears once and
    the (2, 0)/(0, 5) collision holds both members."""
    system, meshes, fn = toy()
    fe1 = 0.6 * fn[0]
    r = solve_harmonic_balance(system, meshes, [fe1, RATIO * fe1],
                               options=SolverOptions(harmonics=8))
    ref = base_frequency_hbm(system, meshes, fe1, 80)
    n_line = np.rint(r.frequencies[0] / (fe1 / 5)).astype(int)
    assert np.unique(n_line).size == n_line.size                 # summed exactly once
    assert np.all(n_line == np.unique(np.rint(5 * np.arange(-8, 9)[:, None]
                                              + 2 * np.arange(-8, 9)[None]).clip(0)))
    i = r.line([2, 0])
    assert i == r.line([0, 5])
    assert {tuple(k) for k in r.line_members[i]} >= {(2, 0), (0, 5), (4, -5)}
    for m in range(2):
        big = np.abs(ref[m]).max()
        keep = np.abs(ref[m, n_line]) > 1e-4 * big
        assert keep.sum() > 10
        err = np.abs(r.dte[0, m, keep] - ref[m, n_line[keep]]) / big
        assert err.max() < 1e-6, err.max()


def test_two_mesh_newmark_and_spectral():
    """Reference: Newmark (modal, exact common period 5/fe1, 150/300 steps per fe1 period,
    Richardson) for the two-mesh lattice: the 8 largest DTE lines of each mesh within 0.5 %
    relative to the largest line; the spectral iteration equals the direct reduced solve
    within 1e-9 of the largest line where it converges."""
    system, meshes, fn = toy()
    fe1 = np.array([0.6 * fn[0], 0.45 * fn[1]])
    fe = np.stack([fe1, RATIO * fe1], axis=1)
    out = [displacement_output("theta", [0, 1, 2], 3)]
    hb = solve_harmonic_balance(system, meshes, fe, out, SolverOptions(harmonics=6))
    nm = solve_newmark(system, meshes, fe, out,
                       SolverOptions(harmonics=6, steps_per_period=150, richardson=True))
    for s in range(2):
        for m in range(2):
            big = np.abs(hb.dte[s, m]).max()
            top = np.argsort(-np.abs(hb.dte[s, m]))[:8]
            err = np.abs(nm.dte[s, m, top] - hb.dte[s, m, top]) / big
            assert err.max() < 5e-3, err
    sp = solve_spectral(system, meshes, fe, out, SolverOptions(harmonics=6))
    assert sp.diagnostics["converged"].all()
    scale = np.abs(hb.dte).max()
    np.testing.assert_allclose(sp.dte, hb.dte, rtol=0, atol=1e-9 * scale)
    assert modal_reduction(system).n_modes == 2


def chain4():
    """4-inertia torsional chain with 3 meshes (general lattice), modal damping 3 %."""
    inertia = np.array([0.01, 0.05, 0.08, 0.3])
    d = np.array([[0.03, 0.075, 0.0, 0.0],
                  [0.0, 0.03, 0.06, 0.0],
                  [0.0, 0.0, 0.04, 0.1]])
    km = np.array([1e8, 2e8, 3e8])
    m = np.diag(inertia)
    k = (km[:, None, None] * np.einsum("mi,mj->mij", d, d)).sum(axis=0)
    lam, phi = sla.eigh(k, m)
    lam, phi = lam[1:], phi[:, 1:]
    c = m @ phi @ np.diag(2 * ZETA * np.sqrt(lam)) @ phi.T @ m
    return m, k, c, d, km, np.sqrt(lam) / (2 * np.pi)


def test_three_mesh_lattice():
    """Reference 1: a 2-mesh reduced problem on the same K̄ (exact identity): with the third
    mesh idle (constant stiffness, no STE lines) the 3-D lattice gives the 2-mesh lines within
    1e-10 of the largest line. Reference 2: Newmark (modal, exact common period 5/fe1,
    Richardson 100/200 steps per fe1 period) with all three meshes fluctuating
    (fe2/fe1 = 2/5, fe3/fe1 = 1/5): the 6 largest DTE lines of each mesh within 0.5 % of the
    largest line."""
    m, k, c, d, km, fn = chain4()
    lines = [(km[0] * np.array([1.0, 0.1]), [2e-5, 1e-6]),
             (km[1] * np.array([1.0, 0.08j]), [1.5e-5, 0.8e-6 * np.exp(0.3j)]),
             (km[2] * np.array([1.0, 0.05]), [1e-5, 0.5e-6j])]
    fe1 = 0.55 * fn[0]
    fe = np.array([[fe1, 0.4 * fe1, 0.2 * fe1]])
    three = linear_system(m, k, c, d, km)
    idle = [MeshExcitation(d[i], *lines[i]) for i in range(2)] + [
        MeshExcitation(d[2], [km[2]], [0.0])]
    r3 = solve_harmonic_balance(three, idle, fe, options=SolverOptions(harmonics=4))
    two = linear_system(m, k, c, d[:2], km[:2])
    r2 = solve_harmonic_balance(two, idle[:2], fe[:, :2], options=SolverOptions(harmonics=4))
    big = np.abs(r2.dte).max()
    for i, orders in enumerate(r2.mesh_orders):
        j = r3.line(list(orders) + [0])
        np.testing.assert_allclose(r3.dte[0, :2, j], r2.dte[0, :, i], rtol=0, atol=1e-10 * big)
    assert np.abs(r3.dte[0, 2]).max() > 0          # the idle mesh still deflects
    meshes = [MeshExcitation(d[i], *lines[i]) for i in range(3)]
    hb = solve_harmonic_balance(three, meshes, fe, options=SolverOptions(harmonics=4))
    nm = solve_newmark(three, meshes, fe,
                       options=SolverOptions(harmonics=4, steps_per_period=100, richardson=True))
    for mi in range(3):
        scale = np.abs(hb.dte[0, mi]).max()
        top = np.argsort(-np.abs(hb.dte[0, mi]))[:6]
        assert np.abs(nm.dte[0, mi, top] - hb.dte[0, mi, top]).max() < 5e-3 * scale
