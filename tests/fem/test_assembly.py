"""Assembly of drive-train matrices: closed forms, identities and a code-to-code reference."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from pipeline.fem.assembly import assemble, damping_matrix, stiffness_matrix
from pipeline.fem.builder import mesh_damping, mesh_equivalent_mass
from pipeline.fem.examples import gear_chain, two_shaft_helical
from pipeline.fem.mesh_vector import cylindrical_mesh
from pipeline.fem.model import DOF_NAMES, Disk, DriveTrain, Mesh, Node, Shaft
from pipeline.fem.static import rigid_modes, solve_static

from .fem_helpers import STEEL, frequencies, reduce


def test_torsional_gear_pair_frequency():
    """Kind: closed form (docs/validation.md §2): a helical pair free in torsion with the
    translations and tilts locked has ω² = k̄ (r_b1²/I₁ + r_b2²/I₂) (k̄ along the transverse
    line of action; = k_n cos²βb (…) with the normal stiffness) and one zero mode (1e-10)."""
    an, beta = np.radians(20.0), np.radians(18.0)
    at = np.arctan(np.tan(an) / np.cos(beta))
    bb = np.arcsin(np.sin(beta) * np.cos(an))
    r1, r2, i1, i2, kbar = 0.04, 0.11, 2e-3, 6e-2, 8e8
    axis = (0.0, 0.6, 0.8)
    c1 = np.array([0.0, 0.0, 0.0])
    c2 = c1 + (r1 + r2) * np.array([1.0, 0.0, 0.0])
    geo = cylindrical_mesh(c1, c2, axis, axis, r1, r2, at, bb, 1, "drive", "left")
    model = DriveTrain(
        nodes=(Node("a", 0.0, tuple(c1)), Node("b", 0.0, tuple(c2))),
        shafts=(Shaft("a", axis, tuple(c1), ()), Shaft("b", axis, tuple(c2), ())),
        disks=(Disk(0, 1.0, i1, 1e-3), Disk(1, 4.0, i2, 3e-2)),
        meshes=(Mesh((0, 1), geo.vector, kbar),),
    )
    sysm = assemble(model)
    a = np.asarray(axis)
    keep = np.zeros((2, 12))
    keep[0, 3:6], keep[1, 9:12] = a, a
    cons = np.vstack([np.eye(12)[i] for i in range(12)])
    cons = cons - (cons @ keep.T) @ keep  # remove the two spin directions from the constraints
    _, (k, m) = reduce(cons, sysm.stiffness, sysm.mass)
    w = frequencies(k, m)
    rb1, rb2 = r1 * np.cos(at), r2 * np.cos(at)
    assert w[0] < 1e-6 * w[1]
    assert w[1] ** 2 == pytest.approx(kbar * (rb1**2 / i1 + rb2**2 / i2), rel=1e-10)


def test_b4_euler_bernoulli_reference_frequencies():
    """Kind: second solver / code-to-code (model B4 of docs/validation.md §3, an independent
    throwaway Euler–Bernoulli implementation [C]): first elastic modes 186, 344, 345, 351 and
    492 Hz (printed to the Hz) reproduced within 0.5 % with shear and rotary inertia off;
    with Timoshenko elements every one of them drops (shear and rotary inertia soften)."""
    ref = np.array([186.0, 344.0, 345.0, 351.0, 492.0])
    out = {}
    for timo in (False, True):
        model, _ = two_shaft_helical(shear=timo, rotary_inertia=timo)
        sysm = assemble(model)
        f = frequencies(sysm.stiffness.toarray(), sysm.mass.toarray()) / (2 * np.pi)
        assert f[0] < 1e-3 * f[1]  # the kinematic mode
        out[timo] = f[1:6]
    np.testing.assert_allclose(out[False], ref, rtol=5e-3)
    assert np.all(out[True] < out[False])


def test_mesh_compliance_identity():
    """Kind: identity (docs/modes.md §2, docs/equations.md §2): for a pair free in torsion
    k̄ D K̄⁺ Dᵀ = 1 (Σ_j ρ_j = 1); solved with the projected static solver (1e-9)."""
    model, _ = two_shaft_helical()
    sysm = assemble(model)
    d = sysm.mesh_vectors.toarray()[0]
    q = solve_static(sysm.stiffness, d)
    assert sysm.mesh_stiffness[0] * (d @ q) == pytest.approx(1.0, rel=1e-9)


def test_system_matrix_properties_and_dof_table():
    """Kind: closed form. On a generated 5,000+-DoF chain: M, K, C symmetric, each G_s skew
    and confined to shaft s's DoFs, one kinematic mode; the DoF table lists node, shaft,
    station, position and DoF name consistently with the nodes."""
    model, _ = gear_chain(n_shafts=11, elements_per_shaft=80)
    assert model.n_dof >= 5000
    sysm = assemble(model, rayleigh_mass=2.0, rayleigh_stiffness=1e-6)
    for mat in (sysm.mass, sysm.stiffness, sysm.damping):
        assert sp.linalg.norm(mat - mat.T) <= 1e-12 * sp.linalg.norm(mat)
    dofs = sysm.dofs
    for name, g in sysm.gyroscopic.items():
        assert sp.linalg.norm(g + g.T) <= 1e-14 * sp.linalg.norm(g)
        rows = np.unique(g.tocoo().row)
        assert np.all(dofs.shaft[rows] == name)
    assert sysm.mesh_vectors.shape == (len(model.meshes), model.n_dof)
    assert sysm.mesh_names == tuple(f"mesh{i}" for i in range(len(model.meshes)))
    assert len(sysm.bearing_names) == len(model.bearings)
    assert rigid_modes(sysm.stiffness, expected=1).shape == (model.n_dof, 1)
    n = 123
    assert dofs.node[6 * n + 4] == n and dofs.dof[6 * n + 4] == DOF_NAMES[4]
    assert dofs.shaft[6 * n] == model.nodes[n].shaft
    assert dofs.station[6 * n] == model.nodes[n].station
    np.testing.assert_allclose(dofs.position[6 * n + 5], model.nodes[n].position)
    assert dofs.index(n, "theta_z") == 6 * n + 5


def test_damping_matrix_composition():
    """Kind: closed form. C = αM + βK̄ + Σ c_m DᵀD + bearing damping, with
    c_m = 2ζ_m √(k̄ m_eq), m_eq = I₁I₂/(I₁ r_b2² + I₂ r_b1²) (docs/equations.md §4)."""
    model, info = two_shaft_helical()
    geo = info["mesh_geometry"][0]
    i1, i2 = 0.5 * 1.5 * 0.045**2, 0.5 * 10.0 * 0.120**2
    cm = mesh_damping(1.5e9, 0.07, i1, i2, geo.lever_1, geo.lever_2)
    meq = i1 * i2 / (i1 * geo.lever_2**2 + i2 * geo.lever_1**2)
    assert mesh_equivalent_mass(i1, i2, geo.lever_1, geo.lever_2) == pytest.approx(meq)
    assert cm == pytest.approx(2 * 0.07 * np.sqrt(1.5e9 * meq), rel=1e-14)
    m0 = model.meshes[0]
    damped = DriveTrain(model.nodes, model.shafts, model.disks, model.bearings, model.inertias,
                        (Mesh(m0.nodes, m0.vector, m0.stiffness, cm),))
    sysm = assemble(damped, rayleigh_mass=3.0, rayleigh_stiffness=2e-5)
    d = sysm.mesh_vectors.toarray()[0]
    expect = 3.0 * sysm.mass.toarray() + 2e-5 * sysm.stiffness.toarray() + cm * np.outer(d, d)
    np.testing.assert_allclose(sysm.damping.toarray(), expect, rtol=1e-12, atol=1e-9)
    c0 = damping_matrix(damped)
    assert abs(c0 - cm * sp.csr_matrix(np.outer(d, d))).max() < 1e-9


def test_gyroscopic_moment_of_a_rigid_tilt():
    """Kind: closed form (rigid rotor, dH/dt): for a rigid tilt rate e of a whole shaft the
    gyroscopic load G_s q̇ has zero resultant force and resultant moment −I_p,tot a × e about
    the origin, I_p,tot = ρ J L + Σ disk I_p (1e-10); the other shaft's G is untouched."""
    model, _ = two_shaft_helical()
    sysm = assemble(model)
    e = np.array([0.3, -0.4, 0.0])
    name = "wheel"
    shaft = model.shaft(name)
    qd = np.zeros(model.n_dof)
    for n, node in enumerate(model.nodes):
        if node.shaft == name:
            qd[6 * n: 6 * n + 3] = np.cross(e, node.position)
            qd[6 * n + 3: 6 * n + 6] = e
    load = sysm.gyroscopic[name] @ qd
    force = load.reshape(-1, 6)[:, :3].sum(axis=0)
    pos = np.array([n.position for n in model.nodes])
    moment = (load.reshape(-1, 6)[:, 3:] + np.cross(pos, load.reshape(-1, 6)[:, :3])).sum(axis=0)
    ip = STEEL.density * np.pi * 0.07**4 / 32 * 0.4 + 0.5 * 10.0 * 0.12**2 + 0.5
    a = np.asarray(shaft.axis)
    np.testing.assert_allclose(force, 0.0, atol=1e-12)
    np.testing.assert_allclose(moment, -ip * np.cross(a, e), rtol=1e-10, atol=1e-14)
    assert abs(sysm.gyroscopic["pinion"] @ qd).max() == 0.0
    assert stiffness_matrix(model, include_meshes=False).nnz < sysm.stiffness.nnz


def test_damping_at_speed():
    """Kind: closed form. C(Ω) = C + Σ_s Ω_s G_s (docs/frames.md §4): the speed-dependent damping
    equals the explicit sum and is no longer symmetric (gyroscopic part skew)."""
    model, _ = two_shaft_helical(elements=8)
    sysm = assemble(model, rayleigh_stiffness=1e-6)
    c = sysm.damping_at({"pinion": 100.0, "wheel": -37.5})
    ref = sysm.damping + 100.0 * sysm.gyroscopic["pinion"] - 37.5 * sysm.gyroscopic["wheel"]
    assert abs(c - ref).max() < 1e-12
    assert abs(c - c.T).max() > 1e-3


def test_drive_train_rejects_bad_references():
    """Kind: input check. Unknown shafts, out-of-range nodes and malformed matrices are
    reported when the DriveTrain is created."""
    node = Node("a", 0.0, (0.0, 0.0, 0.0))
    shaft = Shaft("a", (1.0, 0.0, 0.0), (0.0, 0.0, 0.0), ())
    with pytest.raises(ValueError, match="unknown shaft"):
        DriveTrain(nodes=(Node("b", 0.0, (0.0, 0.0, 0.0)),), shafts=(shaft,))
    with pytest.raises(ValueError, match="refers to node 3"):
        DriveTrain(nodes=(node,), shafts=(shaft,), disks=(Disk(3, 1.0, 1.0, 1.0, "g"),))
    with pytest.raises(ValueError, match="12-vector"):
        DriveTrain(nodes=(node, node), shafts=(shaft,), meshes=(Mesh((0, 1), np.zeros(6), 1.0),))
    with pytest.raises(ValueError, match="duplicate shaft"):
        DriveTrain(nodes=(node,), shafts=(shaft, shaft))


def test_one_material_for_contact_and_shafts():
    """Kind: input check + closed form. The shaft elements take the gears' Material: G is
    E/(2(1 + ν)) unless given (exact), a contact-only material (no density) is refused by a
    shaft element, and a negative density or non-positive shear modulus by the material."""
    from pipeline.fem.builder import DriveTrainBuilder
    from pipeline.fem.model import BeamElement, Material
    from pipeline.gears.spec import Material as GearMaterial

    assert Material is GearMaterial
    steel = Material(youngs_modulus=210e9, poisson_ratio=0.3, density=7850.0)
    assert steel.G == 210e9 / 2.6
    assert Material(youngs_modulus=210e9, poisson_ratio=0.3, shear_modulus=8e10).G == 8e10
    contact_only = Material(youngs_modulus=206e9, poisson_ratio=0.3)
    with pytest.raises(ValueError, match="density"):
        BeamElement((0, 1), 0.1, 0.05, 0.0, contact_only)
    with pytest.raises(ValueError, match="density"):
        DriveTrainBuilder().add_shaft("s", contact_only, (1, 0, 0), (0, 0, 0), [(0.2, 0.05, 0.0)])
    with pytest.raises(ValueError, match="density"):
        Material(youngs_modulus=210e9, poisson_ratio=0.3, density=-1.0)
    with pytest.raises(ValueError, match="shear_modulus"):
        Material(youngs_modulus=210e9, poisson_ratio=0.3, shear_modulus=0.0)
