"""Internal damping forms (pipeline.fem.damping) and the modal-ratio fit
(pipeline.modal.damping_fit) on the two-shaft helical pair B4 of docs/validation.md §3, with
a coupling between the shafts added.

References: closed forms (rigid motions transmit no internal force: K_g E = 0 for every
unsupported element group, so β K_g E = 0, and the projector identity M̃ R = 0, M̃ x = M x for
x M-orthogonal to R); the exact algebra of Rayleigh's β K̄ written per group and of the
Woodbury identity; a second solver for the fitted ratios (state-space complex modes).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp

from pipeline.dynamics.model import OutputOperator
from pipeline.dynamics.receptances import receptances
from pipeline.fem import assembly, static
from pipeline.fem.bearing import bearing_matrix, bearing_to_housing
from pipeline.fem.damping import (
    damping_groups,
    ground_damping,
    ground_leak,
    rigid_motions,
    with_group_damping,
)
from pipeline.fem.examples import two_shaft_helical
from pipeline.fem.model import Bearing
from pipeline.modal.damping_fit import fit_modal_ratio
from pipeline.modal.eigen import mean_modes

from .fem_helpers import state_space_modes


@pytest.fixture(scope="module")
def train():
    """Model B4 (docs/validation.md §3) with bearing damping and a soft axial and tilt coupling
    between the two shaft ends (free in the kinematic rotation)."""
    model, _ = two_shaft_helical(elements=12)
    cb = bearing_matrix(radial=1e3, axial=5e2)
    bearings = [dataclasses.replace(b, damping=bearing_to_housing(cb, (0, 0, 1)))
                for b in model.bearings]
    a = model.node_index("pinion", 0.0)
    b = model.node_index("wheel", 0.0)
    coupling = Bearing(a, np.diag([0.0, 0.0, 1e6, 1e3, 1e3, 0.0]),
                       np.diag([0.0, 0.0, 10.0, 0.1, 0.1, 0.0]), other=b, name="coupling")
    meshes = [dataclasses.replace(m, damping=500.0) for m in model.meshes]
    return dataclasses.replace(model, bearings=(*bearings, coupling), meshes=tuple(meshes))


def test_group_damping_is_internal(train):
    """Closed form: with E the six rigid motions of the whole train, (C − C_B,ground) E = 0 for
    β K_g of every group and α M̃_s of every shaft (1e-12 relative); α M leaks (> 1e-3)."""
    groups = damping_groups(train)
    assert [g.kind for g in groups].count("bearing") == len(train.bearings)
    for i, g in enumerate(groups):
        beta = np.zeros(len(groups))
        alpha = np.zeros(len(groups))
        beta[i] = 1e-5
        if g.kind == "shaft":
            alpha[i] = 300.0
        damped = with_group_damping(train, groups, beta, alpha)
        assert ground_leak(damped) < 1e-12, g.name
    assert ground_leak(train, assembly.damping_matrix(train, rayleigh_mass=1.0)) > 1e-3
    # the leak measure sees the ground bearings' share as legitimate, not as internal
    e = rigid_motions(train)
    assert np.abs(ground_damping(train) @ e).max() > 0


def test_relative_mass_is_the_mass_without_the_shaft_rigid_motions(train):
    """Projector identities: α M̃_s R = 0 and α M̃_s x = α M_s x for x M-orthogonal to R."""
    shaft = dataclasses.replace(train.shafts[0], mass_damping=2.0)
    model = dataclasses.replace(train, shafts=(shaft, *train.shafts[1:]))
    c = assembly.shaft_damping(model, shaft).toarray()
    idx = np.flatnonzero(np.repeat([n.shaft == shaft.name for n in model.nodes], 6))
    m = assembly.mass_matrix(model).toarray()[np.ix_(idx, idx)]
    r = assembly.node_rigid_motions([model.nodes[i // 6].position for i in idx[::6]])
    assert np.abs(c[np.ix_(idx, idx)] @ r).max() < 1e-12 * np.abs(c).max()
    x = np.random.default_rng(1).standard_normal(idx.size)
    x -= r @ np.linalg.solve(r.T @ m @ r, r.T @ m @ x)
    np.testing.assert_allclose(c[np.ix_(idx, idx)] @ x, 2.0 * m @ x,
                               atol=1e-12 * np.abs(2.0 * m @ x).max())
    outside = np.setdiff1d(np.arange(model.n_dof), idx)
    assert not np.any(c[outside])


def test_rayleigh_stiffness_per_group_is_beta_k_with_its_bearing_share_in_the_loads(train):
    """Exact: β on every group gives C + β K̄, and the bearing load operator's C_B gains
    β K_B (so the bearing share of β K̄ is part of the bearing loads)."""
    beta = 3e-6
    groups = damping_groups(train)
    damped = with_group_damping(train, groups, np.full(len(groups), beta))
    want = assembly.damping_matrix(train) + beta * assembly.stiffness_matrix(train)
    got = assembly.damping_matrix(damped)
    assert abs(got - want).max() < 1e-12 * abs(want).max()
    bk, bc0 = static.bearing_load_operators(train)
    _, bc = static.bearing_load_operators(damped)
    assert abs(bc - (bc0 + beta * bk)).max() < 1e-12 * abs(bc).max()


def test_low_rank_factors_and_woodbury_direct_receptances(train):
    """Exact algebra: S + U W Uᵀ = C, and the direct receptances with the Woodbury identity
    equal those of the plain sparse C (1e-10)."""
    groups = damping_groups(train)
    alpha = np.array([400.0 if g.kind == "shaft" else 0.0 for g in groups])
    damped = with_group_damping(train, groups, np.full(len(groups), 1e-6), alpha)
    mats = assembly.assemble(damped)
    s, u, w = mats.damping_low_rank
    assert abs(s + u @ sp.csr_matrix(w) @ u.T - mats.damping).max() \
        < 1e-12 * abs(mats.damping).max()
    bk, bc = static.bearing_load_operators(damped)
    out = [OutputOperator("bearings", bk, bc)]
    omega = np.array([2.0 * np.pi * 150.0, 2.0 * np.pi * 2300.0])
    h1, g1 = receptances(mats, omega, out, reduction="direct")
    plain = dataclasses.replace(mats, damping_low_rank=None)
    h2, g2 = receptances(plain, omega, out, reduction="direct")
    np.testing.assert_allclose(h1, h2, rtol=1e-10, atol=1e-10 * np.abs(h2).max())
    np.testing.assert_allclose(g1, g2, rtol=1e-10, atol=1e-10 * np.abs(g2).max())
    # a stale factor (damping replaced after assembly) is not used
    stale = dataclasses.replace(mats, damping=sp.csr_matrix(mats.damping * 2.0))
    h3, _ = receptances(stale, omega, out, reduction="direct")
    h4, _ = receptances(dataclasses.replace(stale, damping_low_rank=None), omega, out,
                        reduction="direct")
    np.testing.assert_allclose(h3, h4, rtol=1e-10, atol=1e-10 * np.abs(h4).max())


@pytest.fixture(scope="module")
def fitted(train):
    mats = assembly.assemble(train)
    fit = fit_modal_ratio(train, mats, 0.02, 3000.0)
    damped = with_group_damping(train, fit.groups, fit.coefficients, fit.mass_coefficients)
    return mats, fit, damped


def test_fitted_ratios_are_those_of_the_assembled_matrix(fitted):
    """Independent path: φ_jᵀ (C_fitted − C) φ_j / (2ω_j) of the assembled damping equals the
    fit's ζ_j of eq. (1) (1e-10); the coefficients are ≥ 0 and the damping internal."""
    mats, fit, damped = fitted
    basis = mean_modes(mats, frequency_limit=fit.band, model=damped)
    extra = assembly.damping_matrix(damped) - mats.damping
    zeta = np.einsum("ij,ij->j", basis.shapes, extra @ basis.shapes) / (2.0 * basis.angular)
    np.testing.assert_allclose(zeta, fit.ratios, rtol=1e-10)
    assert np.all(fit.coefficients >= 0) and np.all(fit.mass_coefficients >= 0)
    assert ground_leak(damped) < 1e-12
    lo, hi, rms = fit.spread
    assert lo < 0 < hi and rms < 0.5, fit.summary()


def test_fitted_ratios_against_complex_modes(fitted):
    """Second solver: state-space eigenvalues λ of M q̈ + C q̇ + K q = 0 with the fitted damping
    give −Re λ/|λ| = ζ_phys,j + ζ_j (first-order perturbation, light damping) within 15 % for
    the modes of the band whose neighbours are ≥ 5 % away in frequency."""
    mats, fit, damped = fitted
    c = assembly.damping_matrix(damped).toarray()
    lam, _ = state_space_modes(mats.mass.toarray(), c, mats.stiffness.toarray())
    lam = lam[(lam.imag > 1.0)]
    basis = mean_modes(mats, frequency_limit=fit.band, model=damped)
    phys = np.einsum("ij,ij->j", basis.shapes, mats.damping @ basis.shapes) / (2 * basis.angular)
    f = basis.frequencies
    checked = 0
    for j, fj in enumerate(f):
        others = np.delete(f, j)
        if np.min(np.abs(others - fj)) < 0.05 * fj:
            continue
        near = lam[np.argmin(np.abs(np.abs(lam) - basis.angular[j]))]
        got = -near.real / abs(near)
        assert got == pytest.approx(phys[j] + fit.ratios[j], rel=0.15), fj
        checked += 1
    assert checked >= 5


def test_one_mode_band_is_fitted_exactly(train):
    """Closed form: one equation, one non-negative solution: ζ_1 = ζ (1e-10)."""
    mats = assembly.assemble(train)
    f1 = mean_modes(mats, count=2, model=train).frequencies
    fit = fit_modal_ratio(train, mats, 0.03, 0.5 * (f1[0] + f1[1]))
    assert fit.frequencies.size == 1
    assert fit.ratios[0] == pytest.approx(0.03, rel=1e-10)
    with pytest.raises(ValueError, match="no elastic mode"):
        fit_modal_ratio(train, mats, 0.03, 0.5 * f1[0])
