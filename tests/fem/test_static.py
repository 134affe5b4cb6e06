"""Static equilibrium of geared two-shaft trains (docs/equations.md §5)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from pipeline.fem.assembly import assemble, dof_table, stiffness_matrix
from pipeline.fem.bearing import bearing_matrix
from pipeline.fem.builder import DriveTrainBuilder
from pipeline.fem.frames import unit
from pipeline.fem.mesh_vector import bevel_mesh, cylindrical_mesh
from pipeline.fem.static import (
    SingularSupportError,
    bearing_loads,
    mesh_forces,
    null_space,
    rigid_modes,
    solve_static,
    torque_load,
)

from .fem_helpers import STEEL

AN = np.radians(20.0)
BEARING = bearing_matrix(radial=3e8, axial=1e8, tilt=1e4)
T1 = 250.0  # input torque [N·m]


def cylindrical_train(beta_deg=0.0, axis=(1.0, 2.0, 2.0), hand="right", sense=1):
    """Pinion (z = 20) and wheel (z = 48), m_n = 5 mm, shafts along an oblique axis."""
    a = unit(axis)
    beta = np.radians(beta_deg)
    r1, r2 = 20 * 0.005 / (2 * np.cos(beta)), 48 * 0.005 / (2 * np.cos(beta))
    ec = unit(np.cross(a, [0.3, -1.0, 0.2]))
    o1 = np.array([0.1, -0.05, 0.02])
    o2 = o1 + (r1 + r2) * ec
    b = DriveTrainBuilder()
    b.add_shaft("pinion", STEEL, a, o1, [(0.15, 0.05, 0.0), (0.25, 0.045, 0.01)],
                stations=[0.05, 0.2, 0.35], max_element_length=0.03)
    b.add_shaft("wheel", STEEL, a, o2, [(0.4, 0.07, 0.02)], stations=[0.05, 0.2, 0.35],
                elements_per_section=10)
    for s in ("pinion", "wheel"):
        for st in (0.05, 0.35):
            b.add_bearing(s, st, BEARING, name=f"{s}{st}")
    b.add_disk("pinion", 0.2, 1.5, 0.002, 0.0012)
    b.add_disk("wheel", 0.2, 10.0, 0.07, 0.036)
    at = np.arctan(np.tan(AN) / np.cos(beta))
    bb = np.arcsin(np.sin(beta) * np.cos(AN))
    geo = cylindrical_mesh(b.position("pinion", 0.2), b.position("wheel", 0.2), a, a, r1, r2,
                           at, bb, sense, "drive", hand if beta_deg else None)
    b.add_mesh(("pinion", 0.2), ("wheel", 0.2), geo.vector, 1.5e9)
    model = b.build()
    return model, geo, (r1, r2, at, beta)


def bevel_train(s=1):
    """Spiral bevel z = 19/71, Σ = 90°, Rm = 0.15 m: pinion along X, gear along Y."""
    b = DriveTrainBuilder()
    a1, a2 = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    b.add_shaft("pinion", STEEL, a1, (0.08, 0, 0), [(0.3, 0.05, 0.0)],
                stations=[0.065, 0.15, 0.25], max_element_length=0.03)
    b.add_shaft("gear", STEEL, a2, (0, 0.1, 0), [(0.3, 0.08, 0.03)],
                stations=[0.045, 0.1, 0.25], max_element_length=0.03)
    b.add_bearing("pinion", 0.15, BEARING)
    b.add_bearing("pinion", 0.25, BEARING)
    b.add_bearing("gear", 0.1, BEARING)
    b.add_bearing("gear", 0.25, BEARING)
    c1, c2 = b.position("pinion", 0.065), b.position("gear", 0.045)
    geo = bevel_mesh((0, 0, 0), a1, a2, 19, 71, 0.15, AN, np.radians(35.0), s, c1, c2)
    b.add_mesh(("pinion", 0.065), ("gear", 0.045), geo.vector, 1.0e9)
    return b.build(), geo


def solve_train(model, geo, input_node, output_node):
    """Input torque T1 on the driver shaft, output reaction −T1/ratio (self-equilibrated)."""
    k = stiffness_matrix(model)
    basis = rigid_modes(k, expected=1, dofs=dof_table(model))
    t2 = -T1 / geo.ratio
    f = torque_load(model, input_node, T1) + torque_load(model, output_node, t2)
    return k, basis, f, solve_static(k, f, basis), t2


def check_equilibrium(model, q, f, mesh_force_on_2, point):
    """Per-shaft and global force and moment balance (about the housing origin)."""
    fb = bearing_loads(model, q)
    shafts = [s.name for s in model.shafts]
    nodes = model.nodes
    scale = np.linalg.norm(mesh_force_on_2) * (1.0 + np.linalg.norm(point))
    for si, name in enumerate(shafts):
        mesh_f = -mesh_force_on_2 if si == 0 else mesh_force_on_2
        idx = [i for i, b in enumerate(model.bearings) if nodes[b.node].shaft == name]
        # applied loads on this shaft
        force, moment = np.zeros(3), np.zeros(3)
        for n, node in enumerate(nodes):
            if node.shaft == name:
                fn = f[6 * n: 6 * n + 6]
                force += fn[:3]
                moment += fn[3:] + np.cross(node.position, fn[:3])
        force += mesh_f
        moment += np.cross(point, mesh_f)
        # bearings: the shaft exerts F_B on the housing, the housing −F_B on the shaft
        fsum = sum(fb[i, :3] for i in idx)
        msum = sum(fb[i, 3:] + np.cross(nodes[model.bearings[i].node].position, fb[i, :3])
                   for i in idx)
        np.testing.assert_allclose(fsum, force, atol=1e-8 * scale)
        np.testing.assert_allclose(msum, moment, atol=1e-8 * scale)
    return fb


@pytest.mark.parametrize("beta_deg", [0.0, 20.0])
def test_cylindrical_pair_static_equilibrium(beta_deg):
    """Kind: equilibrium + closed form. Spur and helical (β = 20°, right hand) pairs on
    oblique parallel shafts, 4 bearings (radial, axial, tilt), torsion free, input torque T1
    at the pinion-shaft end balanced by T2 = −T1/ratio at the wheel-shaft end:
    one kinematic mode; mesh load k̄ D q = T1/r_b1 (1e-9) with normal load T1/(r_b1 cos βb);
    output torque |T2| = T1 z2/z1 and the moment of the mesh force about the wheel axis equals
    it (1e-9); tangential/radial/axial mesh force = Ft, Ft tan αt, Ft tan β; bearing reactions
    balance the applied torques and mesh forces per shaft and globally (forces and moments,
    1e-8 relative); q is orthogonal to the kinematic mode."""
    model, geo, (r1, r2, at, beta) = cylindrical_train(beta_deg)
    n_in = model.node_index("pinion", 0.0)
    n_out = model.node_index("wheel", 0.4)
    k, basis, f, q, t2 = solve_train(model, geo, n_in, n_out)
    assert basis.shape[1] == 1
    assert abs(basis[:, 0] @ q) < 1e-12 * np.linalg.norm(q)
    rb1 = r1 * np.cos(at)
    w = mesh_forces(model, q)[0]
    assert w == pytest.approx(T1 / rb1, rel=1e-9)
    bb = np.arcsin(np.sin(beta) * np.cos(AN))
    assert w * geo.normal_per_load == pytest.approx(T1 / (rb1 * np.cos(bb)), rel=1e-9)
    assert abs(t2) == pytest.approx(T1 * 48 / 20, rel=1e-12)
    force2 = w * geo.direction
    a = model.axis_of(n_out)
    c2 = np.asarray(model.nodes[model.node_index("wheel", 0.2)].position)
    assert abs(np.cross(geo.point - c2, force2) @ a) == pytest.approx(abs(t2), rel=1e-9)
    ft = T1 / r1
    comp = w * geo.normal_per_load
    assert comp * geo.tangential_1 == pytest.approx(ft, rel=1e-9)
    assert comp * geo.radial_1 == pytest.approx(ft * np.tan(at), rel=1e-9)
    assert abs(comp * geo.axial_1) == pytest.approx(ft * np.tan(beta), rel=1e-9, abs=1e-9)
    fb = check_equilibrium(model, q, f, force2, geo.point)
    np.testing.assert_allclose(fb[:, :3].sum(axis=0), 0.0, atol=1e-8 * ft)
    # global moment on the housing = sum of applied torques
    mom = sum(fb[i, 3:] + np.cross(model.nodes[b.node].position, fb[i, :3])
              for i, b in enumerate(model.bearings))
    np.testing.assert_allclose(mom, T1 * a + t2 * a, atol=1e-8 * ft)
    # pinion-shaft bearings carry the axial thrust Ft tan β along the axis
    axial = fb[:2, :3].sum(axis=0) @ a
    assert abs(axial) == pytest.approx(ft * np.tan(beta), rel=1e-8, abs=1e-8 * ft)


def test_kinematic_mode_shape_and_sparse_null_space():
    """Kind: closed form + second solver. The null space of K is the kinematic rotation
    (pinion nodes θ about a, wheel nodes ratio·θ, no translation) to 1e-8; the shift-invert
    Lanczos path (dense_limit = 0) finds the same 1-D space as dense eigh (1e-8)."""
    model, geo, _ = cylindrical_train(20.0)
    k = stiffness_matrix(model)
    dense = null_space(k)
    sparse = null_space(k, dense_limit=0)
    assert dense.shape[1] == sparse.shape[1] == 1
    assert abs(abs(dense[:, 0] @ sparse[:, 0]) - 1.0) < 1e-8
    a = model.axis_of(0)
    expect = np.zeros(model.n_dof)
    for n, node in enumerate(model.nodes):
        expect[6 * n + 3: 6 * n + 6] = a * (1.0 if node.shaft == "pinion" else geo.ratio)
    expect /= np.linalg.norm(expect)
    assert abs(abs(expect @ dense[:, 0]) - 1.0) < 1e-8


@pytest.mark.parametrize(("s", "axial", "radial"), [(1, -0.43225, 0.46973),
                                                     (-1, 0.60908, 0.19106)])
def test_bevel_pair_static_equilibrium(s, axial, radial):
    """Kind: equilibrium + published formula. Spiral bevel z = 19/71, αn = 20°, βm = 35°,
    Σ = 90° (Gleason/ISO 10300 numbers of docs/mesh-vector.md §4) on two shafts with 4 bearings:
    mesh load k̄ D q = T1/rm1 (1e-9); pinion-shaft bearing reactions equal the Gleason axial and
    radial components (axial −0.43225 / +0.60908 and radial 0.46973 / 0.19106 per unit normal load,
    5e-5) along the pinion axis and the pinion radial direction; output torque
    T1 z2/z1 = 3.7368 T1; bearing reactions balance torques and mesh forces per shaft and
    globally (1e-8 relative)."""
    model, geo = bevel_train(s)
    n_in = model.node_index("pinion", 0.3)
    n_out = model.node_index("gear", 0.3)
    k, basis, f, q, t2 = solve_train(model, geo, n_in, n_out)
    rm1 = 0.15 * np.sin(np.arctan(19 / 71))
    w = mesh_forces(model, q)[0]
    assert w == pytest.approx(T1 / rm1, rel=1e-9)
    wn = w * geo.normal_per_load
    assert wn == pytest.approx(T1 / (rm1 * np.cos(AN) * np.cos(np.radians(35.0))), rel=1e-9)
    assert round(abs(t2) / T1, 4) == 3.7368
    force2 = w * geo.direction
    c2 = np.asarray(model.nodes[model.node_index("gear", 0.045)].position)
    assert abs(np.cross(geo.point - c2, force2) @ np.array([0, 1.0, 0])) == pytest.approx(
        abs(t2), rel=1e-9)
    fb = check_equilibrium(model, q, f, force2, geo.point)
    pinion = [i for i, b in enumerate(model.bearings) if model.nodes[b.node].shaft == "pinion"]
    on_pinion = -fb[pinion, :3].sum(axis=0)  # housing on the pinion shaft = −(mesh on pinion)
    mesh_on_pinion = -on_pinion
    e_r1 = np.array([0, 1.0, 0])  # from the pinion axis towards the mean point
    assert mesh_on_pinion @ np.array([1.0, 0, 0]) / wn == pytest.approx(axial, abs=5e-5)
    assert -(mesh_on_pinion @ e_r1) / wn == pytest.approx(radial, abs=5e-5)


@pytest.mark.parametrize("dense_limit", [600, 0])
def test_unsupported_shaft_is_reported(dense_limit):
    """Kind: input check. A geared train whose wheel shaft has no axial support (radial and
    tilt bearings only) has 2 zero modes instead of 1; the error names the wheel shaft's
    axial DoF (shafts along X: 'u') and not the supported input shaft's; dense and sparse
    null-space paths alike."""
    b = DriveTrainBuilder()
    b.add_shaft("in", STEEL, (1, 0, 0), (0, 0, 0), [(0.3, 0.04, 0.0)], stations=[0.1, 0.2],
                elements_per_section=6)
    b.add_shaft("out", STEEL, (1, 0, 0), (0, 0.15, 0), [(0.3, 0.06, 0.0)], stations=[0.1, 0.2],
                elements_per_section=6)
    b.add_bearing("in", 0.0, BEARING)
    b.add_bearing("in", 0.3, BEARING)
    b.add_bearing("out", 0.0, bearing_matrix(radial=3e8, tilt=1e4))
    b.add_bearing("out", 0.3, bearing_matrix(radial=3e8, tilt=1e4))
    geo = cylindrical_mesh(b.position("in", 0.1), b.position("out", 0.1), (1, 0, 0), (1, 0, 0),
                           0.05, 0.10, AN)
    b.add_mesh(("in", 0.1), ("out", 0.1), geo.vector, 1e9)
    model = b.build()
    with pytest.raises(SingularSupportError) as err:
        rigid_modes(stiffness_matrix(model), expected=1, dofs=dof_table(model),
                    dense_limit=dense_limit)
    msg = str(err.value)
    assert "2 zero-energy mode(s)" in msg and "shaft 'out' u" in msg
    assert "shaft 'in' u" not in msg


def test_unbalanced_load_is_rejected_and_damping_part_of_bearing_load():
    """Kind: input check + closed form. An input torque without output reaction does work
    on the kinematic mode and is rejected; F_B = K_B q_B + C_B q̇_B is linear in q̇."""
    model, geo, _ = cylindrical_train(0.0)
    k = stiffness_matrix(model)
    f = torque_load(model, 0, T1)
    with pytest.raises(ValueError, match="not self-equilibrated"):
        solve_static(k, f)
    rng = np.random.default_rng(0)
    q = rng.normal(size=model.n_dof)
    qd = rng.normal(size=model.n_dof)
    fb0 = bearing_loads(model, q)
    b0 = model.bearings[0]
    np.testing.assert_allclose(fb0[0], b0.stiffness @ q[6 * b0.node: 6 * b0.node + 6])
    b = DriveTrainBuilder()
    b.add_shaft("s", STEEL, (0, 1, 1), (0, 0, 0), [(0.2, 0.04, 0.0)], elements_per_section=2)
    b.add_bearing("s", 0.0, BEARING, bearing_matrix(radial=2e3, axial=1e3))
    b.add_bearing("s", 0.2, BEARING, to=("s", 0.1))
    m2 = b.build()
    q, qd = q[: m2.n_dof], qd[: m2.n_dof]
    br = m2.bearings[0]
    np.testing.assert_allclose(bearing_loads(m2, q, qd)[0],
                               br.stiffness @ q[:6] + br.damping @ qd[:6], rtol=1e-12)
    link = m2.bearings[1]
    assert link.other == 1
    # a rigid motion of the whole shaft loads neither bearing of the link type
    rigid = np.zeros(m2.n_dof)
    for n, node in enumerate(m2.nodes):
        rigid[6 * n: 6 * n + 3] = np.cross([0.3, -0.2, 0.1], node.position)
        rigid[6 * n + 3: 6 * n + 6] = [0.3, -0.2, 0.1]
    assert np.abs(bearing_loads(m2, rigid)[1]).max() < 1e-6


def test_unsupported_oblique_shaft_reported_in_shaft_terms():
    """Kind: input check. An oblique shaft held by radial-only bearings (no axial, no tilt
    terms but two bearings) is free axially and in spin: 2 zero modes, reported per shaft as
    'axial translation, spin rotation' whatever the housing DoFs carrying them."""
    b = DriveTrainBuilder()
    b.add_shaft("s", STEEL, (1.0, 2.0, -0.5), (0, 0, 0), [(0.3, 0.04, 0.0)],
                elements_per_section=6)
    b.add_bearing("s", 0.0, bearing_matrix(radial=3e8))
    b.add_bearing("s", 0.3, bearing_matrix(radial=3e8))
    model = b.build()
    with pytest.raises(SingularSupportError, match="shaft 's': axial translation, spin rotation"):
        rigid_modes(stiffness_matrix(model), expected=1, dofs=dof_table(model), model=model)
    b.add_bearing("s", 0.15, bearing_matrix(axial=1e8))
    model = b.build()
    assert rigid_modes(stiffness_matrix(model), expected=1, model=model).shape[1] == 1


def test_builder_meshes_speed_ratios_and_balanced_load():
    """Kind: closed form. Builder-made meshes reproduce the direct mesh vectors; a bevel apex
    found from the two shaft axes gives the Gleason split of docs/mesh-vector.md §3; the kinematic
    speed ratios of a 5-shaft chain are (−R_p/R_w)^k = (−1/2)^k (1e-9); the balanced output torque
    is −T_in/ratio and the static mesh loads are T_in (R_w/R_p)^k / r_b,p along the chain
    (1e-8); mesh damping from ζ_m matches 2ζ√(k̄ m_eq)."""
    from pipeline.fem.builder import mesh_damping
    from pipeline.fem.examples import gear_chain
    from pipeline.fem.static import balanced_torque_load, shaft_speed_ratios

    model, info = gear_chain(n_shafts=5, elements_per_shaft=8, helix_angle_deg=0.0)
    k = stiffness_matrix(model)
    basis = rigid_modes(k, model=model)
    ratios = shaft_speed_ratios(model, basis, info["input"])
    np.testing.assert_allclose([ratios[f"shaft{i}"] for i in range(5)],
                               [(-0.5) ** i for i in range(5)], rtol=1e-9)
    f, t_out = balanced_torque_load(model, basis, info["input"], 40.0, info["output"])
    assert t_out == pytest.approx(-40.0 / (-0.5) ** 4, rel=1e-9)
    q = solve_static(k, f, basis)
    rbp = 0.04 * np.cos(AN)
    loads = mesh_forces(model, q)
    np.testing.assert_allclose(np.abs(loads), 40.0 * 2.0 ** np.arange(4) / rbp, rtol=1e-8)
    assert np.all(loads > 0)  # every mesh in compression on its drive flank

    b = DriveTrainBuilder()
    b.add_shaft("p", STEEL, (1, 0, 0), (0.08, 0, 0), [(0.3, 0.05, 0.0)], stations=[0.065])
    b.add_shaft("g", STEEL, (0, 1, 0), (0, 0.1, 0), [(0.3, 0.08, 0.03)], stations=[0.045])
    b.add_disk("p", 0.065, 1.0, 1e-3, 6e-4)
    b.add_disk("g", 0.045, 8.0, 6e-2, 3e-2)
    geo = b.add_bevel_mesh(("p", 0.065), ("g", 0.045), 1e9, 19, 71, 0.15, AN, np.radians(35.0),
                           1, damping_ratio=0.05)
    _, geo_ref = bevel_train(1)
    np.testing.assert_allclose(geo.vector, geo_ref.vector, atol=1e-15)
    assert geo.axial_1 == pytest.approx(-0.43225, abs=5e-6)
    cm = b.build().meshes[0].damping
    assert cm == pytest.approx(mesh_damping(1e9, 0.05, 1e-3, 6e-2, geo.lever_1, geo.lever_2))
    with pytest.raises(ValueError, match="apex"):
        b2 = DriveTrainBuilder()
        b2.add_shaft("p", STEEL, (-1, 0, 0), (0.08, 0, 0), [(0.3, 0.05, 0.0)])
        b2.add_shaft("g", STEEL, (0, 1, 0), (0, 0.1, 0), [(0.3, 0.08, 0.03)])
        b2.add_bevel_mesh(("p", 0.0), ("g", 0.0), 1e9, 19, 71, 0.15, AN, 0.6, 1)
    model2, geo2, _ = cylindrical_train(20.0)
    bc = DriveTrainBuilder()
    a = model2.shaft("pinion").axis
    for s in model2.shafts:
        bc.add_shaft(s.name, STEEL, a, s.origin, [(0.4, 0.05, 0.0)], stations=[0.2])
    r1, r2 = 20 * 0.005 / (2 * np.cos(np.radians(20))), 48 * 0.005 / (2 * np.cos(np.radians(20)))
    at = np.arctan(np.tan(AN) / np.cos(np.radians(20)))
    bb = np.arcsin(np.sin(np.radians(20)) * np.cos(AN))
    g3 = bc.add_cylindrical_mesh(("pinion", 0.2), ("wheel", 0.2), 1e9, r1, r2, at, bb,
                                 hand="right")
    np.testing.assert_allclose(g3.vector, geo2.vector, atol=1e-15)


def test_mesh_frequency_per_rpm_from_the_pinion_shaft():
    """Kind: closed form. On the 5-shaft chain (speed ratios (−1/2)^k from the kinematic mode),
    mesh k is driven by shaft k, so fe_k/N = z_k |(−1/2)^k| / 60 [Hz/rpm] (1e-9, the ratios'
    accuracy); a tooth count per mesh and positive counts are required."""
    from pipeline.fem.examples import gear_chain
    from pipeline.fem.static import mesh_frequency_per_rpm, shaft_speed_ratios

    model, info = gear_chain(n_shafts=5, elements_per_shaft=8, helix_angle_deg=0.0)
    ratios = shaft_speed_ratios(model, rigid_modes(stiffness_matrix(model), model=model),
                                info["input"])
    teeth = [20, 21, 22, 23]
    np.testing.assert_allclose(mesh_frequency_per_rpm(model, ratios, teeth),
                               [z * 0.5**k / 60.0 for k, z in enumerate(teeth)], rtol=1e-9)
    with pytest.raises(ValueError, match="3 tooth counts for 4 meshes"):
        mesh_frequency_per_rpm(model, ratios, teeth[:3])
    with pytest.raises(ValueError, match="positive"):
        mesh_frequency_per_rpm(model, ratios, [20, 0, 22, 23])


def test_expected_rigid_mode_count_and_grounded_train():
    """Kind: closed form (counting). One kinematic mode per torsional train without torsional
    ground: a geared chain has 1; two unconnected supported shafts have 2 (still 2 with a
    radial-only bearing between them, 1 with a torsional coupling); a torsion term on
    one ground bearing makes a train grounded (0 modes), and then any load (even an
    unbalanced torque) has a unique static solution: the twist of the grounded shaft is
    T L_free/(GJ) (closed form, 1e-9)."""
    from pipeline.fem.examples import gear_chain
    from pipeline.fem.static import expected_rigid_modes

    model, _ = gear_chain(n_shafts=3, elements_per_shaft=8)
    assert expected_rigid_modes(model) == 1
    b = DriveTrainBuilder()
    for name, y in (("a", 0.0), ("b", 0.2)):
        b.add_shaft(name, STEEL, (1, 0, 0), (0, y, 0), [(0.3, 0.04, 0.0)],
                    elements_per_section=6)
        b.add_bearing(name, 0.0, BEARING)
        b.add_bearing(name, 0.3, BEARING)
    model = b.build()
    assert expected_rigid_modes(model) == 2
    assert rigid_modes(stiffness_matrix(model), model=model).shape[1] == 2
    # coaxial shafts end to end: a radial-only link does not join them in torsion, a coupling
    # with a torsional stiffness does
    bc = DriveTrainBuilder()
    for name, x in (("a", 0.0), ("b", 0.3)):
        bc.add_shaft(name, STEEL, (1, 0, 0), (x, 0, 0), [(0.3, 0.04, 0.0)],
                     elements_per_section=6)
        bc.add_bearing(name, 0.15, BEARING)
    bc.add_bearing("a", 0.3, bearing_matrix(radial=1e7, axial=1e7, tilt=1e3), to=("b", 0.0))
    model = bc.build()
    assert expected_rigid_modes(model) == 2
    assert rigid_modes(stiffness_matrix(model), model=model).shape[1] == 2
    bc.add_bearing("a", 0.3, bearing_matrix(torsion=1e4), to=("b", 0.0))
    model = bc.build()
    assert expected_rigid_modes(model) == 1
    assert rigid_modes(stiffness_matrix(model), model=model).shape[1] == 1
    b = DriveTrainBuilder()
    for name, y in (("a", 0.0), ("b", 0.2)):
        b.add_shaft(name, STEEL, (1, 0, 0), (0, y, 0), [(0.3, 0.04, 0.0)],
                    elements_per_section=6)
        b.add_bearing(name, 0.0, BEARING)
        b.add_bearing(name, 0.3, BEARING)
    b.add_bearing("a", 0.1, bearing_matrix(torsion=1e12))
    model = b.build()
    assert expected_rigid_modes(model) == 1
    k = stiffness_matrix(model)
    f = torque_load(model, model.node_index("a", 0.3), 50.0)
    with pytest.raises(SingularSupportError):
        solve_static(k, f, expected=0)
    b2 = DriveTrainBuilder()
    b2.add_shaft("a", STEEL, (1, 0, 0), (0, 0, 0), [(0.3, 0.04, 0.0)], elements_per_section=6)
    b2.add_bearing("a", 0.0, bearing_matrix(radial=3e8, axial=1e8, tilt=1e4, torsion=1e14))
    b2.add_bearing("a", 0.3, BEARING)
    model = b2.build()
    assert expected_rigid_modes(model) == 0
    k = stiffness_matrix(model)
    f = torque_load(model, model.node_index("a", 0.3), 50.0)
    q = solve_static(k, f, model=model)
    twist = q[6 * model.node_index("a", 0.3) + 3]
    gj = STEEL.G * np.pi * 0.04**4 / 32
    assert twist == pytest.approx(50.0 * 0.3 / gj + 50.0 / 1e14, rel=1e-9)


def test_bearing_loads_vectorised_complex():
    """Kind: closed form. For complex harmonic amplitudes Q (n_dof × lines) and Q̇ = iωQ,
    bearing_loads returns K_B Q_B + C_B Q̇_B per line, identical (1e-12) to the per-bearing
    element formula (ground: K_B q; link: K_B B q with B = [A₁, −A₂])."""
    from pipeline.fem.bearing import link_transform

    b = DriveTrainBuilder()
    b.add_shaft("s", STEEL, (0, 1, 1), (0, 0, 0), [(0.2, 0.04, 0.0)], elements_per_section=2)
    b.add_shaft("t", STEEL, (0, 1, 1), (0.01, 0.0, 0.0), [(0.2, 0.04, 0.0)],
                elements_per_section=2)
    b.add_bearing("s", 0.0, BEARING, bearing_matrix(radial=2e3, axial=1e3))
    b.add_bearing("t", 0.2, BEARING, bearing_matrix(radial=5e2, tilt=3.0), to=("s", 0.2),
                  point=(0.005, 0.1, 0.1))
    model = b.build()
    rng = np.random.default_rng(3)
    q = rng.normal(size=(model.n_dof, 4)) + 1j * rng.normal(size=(model.n_dof, 4))
    omega = 2 * np.pi * np.array([0.0, 100.0, 250.0, 1e3])
    fb = bearing_loads(model, q, 1j * omega * q)
    assert fb.shape == (2, 6, 4)
    for line in range(4):
        for i, br in enumerate(model.bearings):
            if br.other is None:
                t = np.eye(6)
                idx = np.arange(6 * br.node, 6 * br.node + 6)
            else:
                t = link_transform(model.nodes[br.node].position, model.nodes[br.other].position,
                                   br.point)
                idx = np.r_[6 * br.node: 6 * br.node + 6, 6 * br.other: 6 * br.other + 6]
            ref = (br.stiffness + 1j * omega[line] * br.damping) @ (t @ q[idx, line])
            np.testing.assert_allclose(fb[i, :, line], ref, rtol=1e-12)


def test_geared_model_frame_invariance():
    """Kind: second solver (the same helical train built along X, Z and an oblique axis):
    the first 40 natural frequencies agree to 1e-9 and the static bearing-load magnitudes
    (force and moment of each bearing) and mesh load to 1e-9 (relative to the largest)."""
    import scipy.linalg as sla

    ref = None
    for axis in [(1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (1.0, 2.0, 2.0)]:
        model, geo, _ = cylindrical_train(20.0, axis=axis)
        sysm = assemble(model)
        lam = sla.eigh(sysm.stiffness.toarray(), sysm.mass.toarray(), eigvals_only=True)
        freqs = np.sqrt(np.abs(lam[1:41]))
        _, _, _, q, _ = solve_train(model, geo, model.node_index("pinion", 0.0),
                                    model.node_index("wheel", 0.4))
        fb = bearing_loads(model, q)
        mags = np.concatenate([np.linalg.norm(fb[:, :3], axis=1),
                               np.linalg.norm(fb[:, 3:], axis=1), mesh_forces(model, q)])
        if ref is None:
            ref = (freqs, mags)
        else:
            np.testing.assert_allclose(freqs, ref[0], rtol=1e-9)
            np.testing.assert_allclose(mags, ref[1], rtol=0, atol=1e-9 * ref[1].max())


def test_sparse_null_space_with_two_trains():
    """Kind: second solver. Two independent geared trains (2 kinematic modes): the
    shift-invert Lanczos path spans the same 2-D space as dense eigh (principal angles
    below 1e-8)."""
    import scipy.linalg as sla

    from pipeline.fem.examples import gear_chain

    m1, _ = gear_chain(n_shafts=2, elements_per_shaft=8)
    k1 = stiffness_matrix(m1)
    k = sp.block_diag([k1, k1], format="csr")
    dense = null_space(k)
    sparse = null_space(k, dense_limit=0)
    assert dense.shape[1] == sparse.shape[1] == 2
    assert np.max(sla.subspace_angles(dense, sparse)) < 1e-8
