"""Modal participation of a response line (pipeline.dynamics.participation)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from pipeline.dynamics.model import OutputOperator, linear_system, modal_reduction
from pipeline.dynamics.participation import generalized_mesh_force, line_participation
from pipeline.dynamics.receptances import modal_damping, receptances


def _direct(system, omega, g, spin=None):
    """Second method: X = Z(ω)⁻¹ Dᵀ g with Z = K − ω²M + iω(C + Ω G), dense."""
    k, m, c = (np.asarray(x.toarray()) for x in (system.stiffness, system.mass, system.damping))
    if spin:
        c = c + sum(om * system.gyroscopic[s].toarray() for s, om in spin.items())
    z = k - omega**2 * m + 1j * omega * c
    return np.linalg.solve(z, system.mesh_vectors.toarray().T @ g)


def test_two_dof_closed_form():
    """Closed form (1e-12): two equal masses m on springs k0 coupled by a mesh k, D = [1, −1],
    Rayleigh damping C = αK. The mesh drives only the antisymmetric mode φ₂ = [1, −1]/√(2m),
    ω₂² = (k0 + 2k)/m: mode 1 contributes exactly 0 and the output q₁ of mode 2 is
    g / (m (ω₂² − ω² + iαω₂²ω)); with all modes kept the residual is 0 and the sum is the
    direct solve."""
    m, k0, k, alpha = 2.0, 1e6, 3e6, 1e-4
    kk = np.array([[k0 + k, -k], [-k, k0 + k]])
    system = linear_system(np.eye(2) * m, kk, alpha * kk, [[1.0, -1.0]], [k])
    basis = modal_reduction(system, damping_ratio=None)
    omega, g = 900.0, np.array([2.0 - 1.0j])
    line = _direct(system, omega, g)[:1]
    part = line_participation(basis, sp.csr_matrix([[1.0, 0.0]]), None, omega, g,
                              modal_damping(basis, None), line)
    w2 = (k0 + 2 * k) / m
    order = np.argsort(basis.frequencies)
    assert abs(part.contributions[0, order[0]]) <= 1e-12 * abs(line[0])
    want = g[0] / (m * (w2 - omega**2 + 1j * alpha * w2 * omega))
    assert abs(part.contributions[0, order[1]] - want) <= 1e-12 * abs(want)
    assert abs(part.residual[0]) <= 1e-12 * abs(line[0])
    assert abs(part.closure[0]) <= 1e-12 * abs(line[0])
    assert part.dominant()[0] == order[1]
    np.testing.assert_allclose(part.shares()[0].sum() + part.residual_share()[0], 1.0,
                               atol=1e-12)


def _gyroscopic_system():
    rng = np.random.default_rng(3)
    n = 6
    a = rng.normal(size=(n, n))
    d = rng.normal(size=(2, n))
    kbar = np.array([2.0, 3.0])
    kk = a @ a.T + n * np.eye(n) + d.T @ np.diag(kbar) @ d
    mass = np.diag(rng.uniform(1.0, 2.0, n))
    gyro = np.zeros((n, n))
    gyro[0, 1], gyro[1, 0], gyro[2, 3], gyro[3, 2] = 0.3, -0.3, 0.2, -0.2
    system = linear_system(mass, kk, 1e-3 * kk + 0.01 * np.eye(n), d, kbar,
                           gyroscopic={"s": gyro})
    out = OutputOperator("y", sp.csr_matrix(rng.normal(size=(3, n))),
                         sp.csr_matrix(rng.normal(size=(3, n)) * 0.1))
    return system, out


def test_gyroscopic_decomposition_stays_exact():
    """Invariant (1e-10): with a spinning shaft C_m(Ω) is not diagonal (the modes couple) and
    with a truncated basis (4 of 6 modes) the static residual is nonzero; the contributions
    plus the residual still equal the line of the modal receptances the solver uses
    (receptances(..., "modal")), for displacement and velocity outputs. Second method (1e-9):
    with every mode kept, they equal a dense direct solve of Z(ω) X = Dᵀ g."""
    system, out = _gyroscopic_system()
    spin = {"s": 40.0}
    omega, g = 2.3, np.array([1.0 + 0.5j, -0.7j])
    for n_modes, method in ((4, "modal"), (6, "direct")):
        basis = modal_reduction(system, n_modes=n_modes, damping_ratio=None)
        cm = modal_damping(basis, spin)
        assert np.abs(cm - np.diag(np.diag(cm))).max() > 1e-3 * np.abs(np.diag(cm)).max()
        if method == "modal":
            _, gr = receptances(system, np.array(omega), [out], "modal", basis, spin)
            line = gr @ g
        else:
            x = _direct(system, omega, g, spin)
            line = out.displacement @ x + 1j * omega * (out.velocity @ x)
        part = line_participation(basis, out.displacement, out.velocity, omega, g, cm, line)
        if n_modes == 4:
            assert np.abs(part.residual).max() > 1e-6 * np.abs(line).max()
        tol = 1e-10 if method == "modal" else 1e-9
        assert np.abs(part.closure).max() <= tol * np.abs(line).max(), method


def test_generalized_mesh_force_closed_form():
    """Closed form (exact): g = (k̄ + iωc) y − F row by row."""
    g = generalized_mesh_force([2.0, 4.0], [0.5, 0.0], 3.0, np.array([1.0, 1j]),
                               np.array([1.0, 2.0]))
    np.testing.assert_allclose(g, [(2.0 + 1.5j) - 1.0, 4j - 2.0], rtol=0, atol=1e-15)
