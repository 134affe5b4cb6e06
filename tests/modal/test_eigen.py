"""Mean-system modes: closed forms, a second (lumped) solver, orthonormality, rigid modes."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.linalg as sla

from pipeline.fem.assembly import assemble
from pipeline.fem.beam import cowper_shear_factor
from pipeline.fem.bearing import bearing_matrix
from pipeline.fem.builder import DriveTrainBuilder
from pipeline.fem.examples import two_shaft_helical
from pipeline.fem.static import SingularSupportError
from pipeline.modal.eigen import ModalError, mean_modes
from pipeline.modal.indicators import mesh_energy_ratio

from .modal_helpers import STEEL, lumped_rotor_pair, restrict, spur_pair_nodes


def test_spur_pair_free_in_torsion_closed_form():
    """Kind: closed form (docs/validation.md §2): a spur pair free in torsion with its translations
    locked (only the two spin DoFs kept) has one rigid kinematic mode and one elastic mode
    ω² = k̄ (r_b1²/I₁ + r_b2²/I₂), k̄ along the transverse line of action; that mode stores
    all its strain energy in the mesh, ρ = 1 (1e-10)."""
    alpha = np.radians(20.0)
    model, geo, (i1, i2) = spur_pair_nodes(alpha=alpha, k_mesh=1.3e9)
    full = assemble(model)
    sysm = restrict(full, [5, 11])  # θZ of both gear nodes
    basis = mean_modes(sysm, expected_rigid=1)
    rb1, rb2 = 0.04 * np.cos(alpha), 0.1 * np.cos(alpha)
    exact = np.sqrt(1.3e9 * (rb1**2 / i1 + rb2**2 / i2))
    assert basis.n_modes == 1 and basis.rigid_shapes.shape == (2, 1)
    assert basis.angular[0] == pytest.approx(exact, rel=1e-10)
    assert mesh_energy_ratio(basis.shapes, sysm)[0, 0] == pytest.approx(1.0, rel=1e-10)
    # kinematic mode: θ2 = −(r1/r2) θ1 about the common +Z axis
    rig = basis.rigid_shapes[:, 0]
    assert rig[1] / rig[0] == pytest.approx(-0.04 / 0.1, rel=1e-10)


@pytest.mark.parametrize("dense_limit", [10_000, 10])
def test_shapes_mass_orthonormal(dense_limit):
    """Kind: invariant (generalised symmetric eigenproblem): ΦᵀMΦ = I, ΦᵀK̄Φ = diag(ω²),
    elastic modes M-orthogonal to the kinematic mode, rigid shapes M-orthonormal with
    K̄N = 0; dense eigh and sparse shift-invert Lanczos give the same frequencies (1e-9)."""
    model, _ = two_shaft_helical(elements=8)
    sysm = assemble(model)
    basis = mean_modes(sysm, model=model, count=40, dense_limit=dense_limit)
    phi, m, k = basis.shapes, sysm.mass, sysm.stiffness
    assert basis.method == ("dense" if dense_limit > 1000 else "sparse")
    np.testing.assert_allclose(phi.T @ (m @ phi), np.eye(40), atol=1e-10)
    kk = phi.T @ (k @ phi)
    np.testing.assert_allclose(kk / basis.angular[:, None] / basis.angular[None, :],
                               np.eye(40), atol=1e-9)
    nr = basis.rigid_shapes
    np.testing.assert_allclose(nr.T @ (m @ nr), np.eye(1), atol=1e-12)
    assert np.abs(nr.T @ (m @ phi)).max() < 1e-10
    assert np.abs(k @ nr).max() < 1e-9 * abs(k).max()
    ref = np.sqrt(sla.eigh(k.toarray(), m.toarray(), eigvals_only=True)[1:41]) / (2 * np.pi)
    np.testing.assert_allclose(basis.frequencies, ref, rtol=1e-9)
    assert np.all(np.diff(basis.frequencies) >= 0)


def test_frequency_limit_and_count_sparse():
    """Kind: invariant: the sparse path with a frequency limit returns exactly the dense
    modes below the limit (count and values, 1e-9); a count caps the list."""
    model, _ = two_shaft_helical(elements=8)
    sysm = assemble(model)
    dense = mean_modes(sysm, model=model)
    sparse = mean_modes(sysm, model=model, frequency_limit=6000.0, dense_limit=10)
    below = dense.frequencies[dense.frequencies <= 6000.0]
    assert sparse.n_modes == below.size > 20
    np.testing.assert_allclose(sparse.frequencies, below, rtol=1e-9)
    capped = mean_modes(sysm, model=model, frequency_limit=6000.0, count=5)
    np.testing.assert_allclose(capped.frequencies, below[:5], rtol=1e-12)
    assert dense.complete and not sparse.complete


def test_unexpected_rigid_mode_is_reported():
    """Kind: error path: a shaft without axial support has a second zero mode; it raises
    SingularSupportError naming the axial translation, or with allow_extra_rigid is set
    apart (2 rigid shapes) with a RuntimeWarning and the report."""
    b = DriveTrainBuilder()
    b.add_shaft("s", STEEL, (0, 0, 1), (0, 0, 0), [(0.4, 0.04, 0.0)], elements_per_section=6)
    kb = bearing_matrix(radial=1e8)
    b.add_bearing("s", 0.0, kb)
    b.add_bearing("s", 0.4, kb)
    model = b.build()
    sysm = assemble(model)
    with pytest.raises(SingularSupportError, match="axial translation"):
        mean_modes(sysm, model=model)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        basis = mean_modes(sysm, model=model, allow_extra_rigid=True)
    assert any("axial translation" in str(w.message) for w in caught)
    assert basis.rigid_shapes.shape[1] == 2 and "axial translation" in basis.rigid_report
    assert basis.frequencies[0] > 100.0


def _lumped_frequencies(p):
    """Hand-built lumped model (independent of pipeline.fem): DoFs x1, y1, θ1, θ_motor, x2, y2,
    θ2, θ_load; lateral stiffness of a mid-span point of a simply supported Timoshenko shaft
    on radial springs, 1/k = L³/48EI + L/4κGA + 1/(2 k_b) (Timoshenko & Gere); torsion GJ/(L/2);
    spur mesh δ = sin α (x1 − x2) + cos α (y1 − y2) + r_b1 θ1 + r_b2 θ2 (docs/mesh-vector.md
    §2, centre line +X, axes +Z)."""
    e, g = STEEL.youngs_modulus, STEEL.G
    L, d = p["length"], p["d"]
    area, inertia, jp = np.pi * d**2 / 4, np.pi * d**4 / 64, np.pi * d**4 / 32
    kappa = float(cowper_shear_factor(STEEL.poisson_ratio, 0.0))
    kl = 1.0 / (L**3 / (48 * e * inertia) + L / (4 * kappa * g * area) + 1 / (2 * p["k_bearing"]))
    kt = g * jp / (L / 2)
    sa, ca = np.sin(p["alpha"]), np.cos(p["alpha"])
    dv = np.array([sa, ca, p["r1"] * ca, 0.0, -sa, -ca, p["r2"] * ca, 0.0])
    k = p["k_mesh"] * np.outer(dv, dv)
    for i in (0, 1, 4, 5):
        k[i, i] += kl
    for a, b in ((2, 3), (6, 7)):
        k[np.ix_([a, b], [a, b])] += kt * np.array([[1, -1], [-1, 1]])
    m = np.diag([p["m1"], p["m1"], p["ip1"], p["i_motor"], p["m2"], p["m2"], p["ip2"],
                 p["i_load"]])
    lam = sla.eigh(k, m, eigvals_only=True)
    assert abs(lam[0]) < 1e-8 * lam[-1]  # the kinematic mode
    return np.sqrt(lam[1:]) / (2 * np.pi)


def test_geared_rotor_against_lumped_second_solver():
    """Kind: independent second solver (hand-built 8-DoF lumped model, see
    ``_lumped_frequencies``). No published natural-frequency table of a coupled lateral–
    torsional two-shaft geared rotor could be read with the tools available here (Kahraman,
    Özgüven, Houser & Zakrajsek 1992 and Lalanne & Ferraris 1998; the published torsional
    geared examples are in ``test_published_geared_rotor.py``), so this covers the coupling:
    two simply supported shafts (quasi-massless, ρ × 1e-6, so the FE is statically exact) with a
    spur pair at mid-span, end inertias, radial bearings. Every lumped frequency is an FE
    frequency (1e-5), and every FE mode that strains the mesh (ρ > 1e-9) is a lumped one
    (the lumped set also holds two lateral modes normal to the line of action, ρ = 0)."""
    model, sysm, par = lumped_rotor_pair()
    basis = mean_modes(sysm, model=model, frequency_limit=5e4)
    hand = _lumped_frequencies(par)
    fe = basis.frequencies
    for f in hand:
        assert np.min(np.abs(fe / f - 1)) < 1e-5, f
    rho = mesh_energy_ratio(basis.shapes, sysm)[:, 0]
    for f in fe[rho > 1e-9]:
        assert np.min(np.abs(hand / f - 1)) < 1e-5, f
    assert np.sum(rho > 1e-9) >= hand.size - 2  # two lateral modes normal to the line of action


def test_b4_regression_euler_bernoulli():
    """Kind: code-to-code regression (model B4 of docs/validation.md §3, tagged [C]: an
    independent throwaway implementation, not a published table): with Euler–Bernoulli
    switches the first elastic modes are 186, 344, 345, 351, 492 Hz (0.5 %)."""
    model, _ = two_shaft_helical(shear=False, rotary_inertia=False)
    basis = mean_modes(assemble(model), model=model, count=5, dense_limit=10)
    np.testing.assert_allclose(basis.frequencies, [186, 344, 345, 351, 492], rtol=5e-3)


def test_numerical_trouble_is_raised():
    """Kind: error path: an eigen-solution whose residual exceeds the accepted bound raises
    ModalError instead of returning (bound 1e-30, never met in double precision); the sparse
    path without a limit or a count is refused."""
    model, _ = two_shaft_helical(elements=4)
    sysm = assemble(model)
    with pytest.raises(ModalError, match="residual"):
        mean_modes(sysm, model=model, max_residual=1e-30)
    with pytest.raises(ValueError, match="frequency_limit or a count"):
        mean_modes(sysm, model=model, dense_limit=10)
