"""Mode indicators: mesh strain-energy ratio identities, energy fractions, labels, bearings."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from pipeline.fem.assembly import assemble
from pipeline.fem.bearing import bearing_matrix, bearing_to_housing
from pipeline.fem.builder import DriveTrainBuilder
from pipeline.fem.examples import two_shaft_helical
from pipeline.fem.model import Bearing
from pipeline.modal.eigen import mean_modes
from pipeline.modal.indicators import (
    critical_modes,
    mesh_energy_ratio,
    mesh_ratio_sum,
    mode_indicators,
)

from .modal_helpers import STEEL


@pytest.fixture(scope="module")
def small_pair():
    model, info = two_shaft_helical(elements=4)
    sysm = assemble(model)
    return model, sysm, mean_modes(sysm, model=model)


def test_rho_sum_is_one_free_in_torsion(small_pair):
    """Kind: identity (docs/modes.md §2): over all elastic modes of a pair free in
    torsion Σ_j ρ_j = k̄ D K̄⁺ Dᵀ = 1 (1e-8); every ρ_j ∈ [0, 1]."""
    model, sysm, basis = small_pair
    assert basis.complete
    rho = mesh_energy_ratio(basis.shapes, sysm)
    assert rho.sum() == pytest.approx(1.0, abs=1e-8)
    assert mesh_ratio_sum(sysm, basis.rigid_shapes)[0] == pytest.approx(1.0, abs=1e-8)
    assert rho.min() >= 0.0 and rho.max() <= 1.0


def test_rho_sum_identity_grounded_in_torsion(small_pair):
    """Kind: identity: with torsional ground springs on both shafts (no rigid mode, the
    mesh force shares its path) Σ_j ρ_j = k̄ D K̄⁻¹ Dᵀ < 1, K̄⁻¹ from a dense inverse (1e-8)."""
    model, _, _ = small_pair
    extra = []
    for shaft, kt in (("pinion", 3e6), ("wheel", 2e7)):
        node = model.node_index(shaft, 0.4)
        k = bearing_to_housing(bearing_matrix(torsion=kt), model.axis_of(node))
        extra.append(Bearing(node, k, name=f"{shaft}_brake"))
    grounded = replace(model, bearings=model.bearings + tuple(extra))
    sysm = assemble(grounded)
    basis = mean_modes(sysm, model=grounded)
    assert basis.rigid_shapes.shape[1] == 0
    d = sysm.mesh_vectors.toarray()[0]
    exact = sysm.mesh_stiffness[0] * d @ np.linalg.solve(sysm.stiffness.toarray(), d)
    assert 0.1 < exact < 1.0 - 1e-3
    assert mesh_energy_ratio(basis.shapes, sysm).sum() == pytest.approx(exact, abs=1e-8)
    assert mesh_ratio_sum(sysm, None)[0] == pytest.approx(exact, abs=1e-10)


def test_energy_fractions_sum_to_one(small_pair):
    """Kind: invariant: K̄ = Σ shafts + Σ bearings + Σ meshes, so the strain fractions sum to 1
    per mode (1e-10); kinetic fractions per shaft and per motion type sum to 1 (1e-10)."""
    model, sysm, basis = small_pair
    ind = mode_indicators(basis, sysm, model)
    np.testing.assert_allclose(ind.total_strain, 1.0, atol=1e-10)
    np.testing.assert_allclose(ind.kinetic.sum(axis=1), 1.0, atol=1e-10)
    np.testing.assert_allclose(ind.motion.sum(axis=(1, 2)), 1.0, atol=1e-10)
    assert ind.shaft_strain.min() > -1e-12 and ind.bearing_strain.min() > -1e-12
    assert ind.mesh_names == ("mesh",) and len(ind.bearing_names) == 4


def test_bearing_loads_balance_inertia_forces(small_pair):
    """Kind: equilibrium: beam and mesh forces are self-equilibrated (D annihilates rigid
    motions), so per mode Σ_b F_B (forces) = ω² Σ_nodes (Mφ)_translations (1e-8 relative),
    and the bearing strain fraction equals φ_Bᵀ F_B / ω² (1e-10)."""
    model, sysm, basis = small_pair
    ind = mode_indicators(basis, sysm, model)
    mphi = (sysm.mass @ basis.shapes).reshape(len(model.nodes), 6, -1)
    inertia = basis.angular**2 * mphi[:, :3].sum(axis=0)  # (3, n_modes)
    total = ind.bearing_force[:, :, :3].sum(axis=1).T
    scale = np.abs(inertia).max(axis=0)
    assert np.max(np.abs(total - inertia) / scale) < 1e-8
    for i, b in enumerate(model.bearings):
        phib = basis.shapes[6 * b.node: 6 * b.node + 6]
        work = np.einsum("im,mi->m", phib, ind.bearing_force[:, i]) / basis.angular**2
        np.testing.assert_allclose(ind.bearing_strain[:, i], work, atol=1e-10)


def test_labels_single_shaft_closed_forms():
    """Kind: closed forms (clamped–free steel shaft, L = 1 m, d = 20 mm, 20 Timoshenko
    elements): torsion f = √(G/ρ)/4L, axial f = √(E/ρ)/4L, first bending
    f = 1.8751²/(2π) √(EI/ρAL⁴) (Euler–Bernoulli; slender, 1 %); the modes at those
    frequencies are labelled torsional, axial and bending, dominated by shaft "s"."""
    b = DriveTrainBuilder()
    length, d = 1.0, 0.02
    b.add_shaft("s", STEEL, (0.3, 1.0, -0.2), (0, 0, 0), [(length, d, 0.0)],
                elements_per_section=20)
    big = 1e13
    b.add_bearing("s", 0.0, bearing_matrix(radial=big, axial=big, tilt=big, torsion=big))
    model = b.build()
    sysm = assemble(model)
    basis = mean_modes(sysm, model=model, frequency_limit=2000.0)
    ind = mode_indicators(basis, sysm, model)
    e, g, rho = STEEL.youngs_modulus, STEEL.G, STEEL.density
    area, inertia = np.pi * d**2 / 4, np.pi * d**4 / 64
    cases = {"torsional": np.sqrt(g / rho) / (4 * length),
             "axial": np.sqrt(e / rho) / (4 * length),
             "bending": 1.8751**2 / (2 * np.pi) * np.sqrt(e * inertia / (rho * area * length**4))}
    for kind, f in cases.items():
        j = int(np.argmin(np.abs(basis.frequencies - f)))
        assert basis.frequencies[j] == pytest.approx(f, rel=1e-2), kind
        assert ind.labels[j] == f"{kind} (s)", (kind, ind.labels[j])


def test_critical_modes_ranked_by_rho(small_pair):
    """Kind: invariant: critical modes are those with ρ above the threshold, by decreasing ρ."""
    model, sysm, basis = small_pair
    ind = mode_indicators(basis, sysm, model)
    crit = critical_modes(ind, 0.05)
    top = ind.mesh_ratio.max(axis=1)
    assert set(crit) == set(np.flatnonzero(top > 0.05)) and crit.size >= 2
    assert np.all(np.diff(top[crit]) <= 0)
