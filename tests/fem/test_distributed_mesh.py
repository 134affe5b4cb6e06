"""Tests of the mesh element distributed over the face width (pipeline.fem.distributed_mesh)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pipeline.fem import assembly, examples, static
from pipeline.fem.distributed_mesh import (
    distributed_mesh,
    face_slices,
    load_centroid,
    open_slices,
    tilt_axis,
)
from pipeline.fem.model import Bearing, DriveTrain, Mesh, Node, Shaft

from .test_mesh_vector import bevel, helical, rigid_motions

AN = np.radians(20.0)
BIG = 1e13  # [N/m, N·m/rad] "rigid" support: 1e4 × k, 1e8 × k b²/12 (round-off beyond)


def element_matrix(slices, k):
    return (slices.vectors.T * (k * slices.weights)) @ slices.vectors


@pytest.mark.parametrize("count", [1, 2, 3, 6])
def test_tilting_stiffness_is_k_b2_over_12(count):
    """Kind: closed form (uniform elastic foundation k/b per unit width). A rotation θ of the
    driver about the tilt axis t = f × w through the mesh point gives δ_s = θ ξ_s, so the
    element's energy qᵀ K q / θ² is the tilting stiffness k b²/12 (Gauss points integrate ξ²
    exactly from S = 2; S = 1, the single point, has none), helical pair β = 25°, tol 1e-12.
    Translations: the force resultant of a uniform approach is k δ̄ whatever S (tol 1e-12)."""
    geo, c1, c2, *_ = helical()
    k, b = 1.3e9, 0.04
    sl = distributed_mesh(geo, c1, c2, b, count)
    kk = element_matrix(sl, k)
    t = tilt_axis(sl, geo.direction)
    q = np.concatenate([np.cross(t, c1 - geo.point), t, np.zeros(6)])   # θ = 1 rad about t at P
    expected = 0.0 if count == 1 else k * b**2 / 12.0
    assert q @ kk @ q == pytest.approx(expected, rel=1e-12, abs=1e-12 * k * b**2)
    np.testing.assert_allclose(sl.vectors @ q, sl.positions * np.linalg.norm(
        np.cross(sl.face, geo.direction)), atol=1e-15)
    assert np.linalg.norm(np.cross(sl.face, geo.direction)) == pytest.approx(1.0, rel=1e-14)
    # a uniform approach (translation along w of the driven gear) loads every slice alike
    u = np.concatenate([np.zeros(6), -geo.direction / (geo.direction @ geo.direction),
                        np.zeros(3)])
    np.testing.assert_allclose(k * sl.weights * (sl.vectors @ u), k * sl.weights, rtol=1e-12)


@pytest.mark.parametrize("make", ["helical", "bevel"])
def test_slices_keep_rigid_motions_and_kinematic_mode(make):
    """Kind: closed form (invariance). Every slice vector annihilates the 6 rigid motions of
    the pair and the kinematic rotation (θ₂ = ratio θ₁ about the gear axes), for cylindrical
    gears (levers constant along the face) and bevel gears (levers ∝ cone distance), tol
    1e-12; S = 1 is the single-point D exactly (weight 1, gap 0)."""
    if make == "helical":
        geo, c1, c2, *_ = helical()
        a1 = a2 = np.array([0.0, 0.0, 1.0])
    else:
        geo, c1, c2, a2 = bevel()
        a1 = np.array([1.0, 0.0, 0.0])
    sl = distributed_mesh(geo, c1, c2, 0.03, 5, crowning=5e-6, misalignment=8e-6)
    assert np.max(np.abs(rigid_motions(c1, c2) @ sl.vectors.T)) < 1e-12
    kin = np.concatenate([np.zeros(3), a1, np.zeros(3), geo.ratio * a2])
    assert np.max(np.abs(sl.vectors @ kin)) < 1e-12 * np.abs(sl.vectors).max()
    assert abs(sl.weights @ sl.gaps) < 1e-20
    one = distributed_mesh(geo, c1, c2, 0.03, 1, crowning=5e-6, misalignment=8e-6)
    np.testing.assert_array_equal(one.vectors[0], geo.vector)
    assert one.weights[0] == 1.0 and one.gaps[0] == 0.0


def test_face_slices_refuse_bad_input():
    """Kind: input check. Zero face width and a non-integer or zero slice count are refused."""
    with pytest.raises(ValueError, match="face width"):
        face_slices(0.0, 3)
    for bad in (0, 2.5, 51):
        with pytest.raises(ValueError, match="slice count"):
            face_slices(0.02, bad)


def tilted_pair(count, tilt_stiffness, misalignment=0.0, k=1.0e9, b=0.04):
    """Spur pair on two single-node shafts (axes +Z, centre line +X): the driven gear held
    rigidly (BIG) except its spin, the driver held in translation and in tilt about the axis
    ⟂ t, its tilt about t = f × w on ``tilt_stiffness`` [N·m/rad], spin free. ``count`` 0:
    the single-point element (no slices)."""
    r1, r2 = 0.04, 0.1
    z = (0.0, 0.0, 1.0)
    c1, c2 = np.zeros(3), np.array([r1 + r2, 0.0, 0.0])
    from pipeline.fem.mesh_vector import cylindrical_mesh

    geo = cylindrical_mesh(c1, c2, z, z, r1, r2, AN)
    sl = distributed_mesh(geo, c1, c2, b, max(count, 1), misalignment=misalignment)
    t = tilt_axis(sl, geo.direction)
    other = np.cross(z, t)
    k1 = np.zeros((6, 6))
    k1[:3, :3] = BIG * np.eye(3)
    k1[3:, 3:] = BIG * np.outer(other, other) + tilt_stiffness * np.outer(t, t)
    k2 = np.diag([BIG] * 5 + [0.0])
    model = DriveTrain(
        nodes=(Node("p", 0.0, tuple(c1)), Node("w", 0.0, tuple(c2))),
        shafts=(Shaft("p", z, tuple(c1), ()), Shaft("w", z, tuple(c2), ())),
        bearings=(Bearing(0, k1, name="b1"), Bearing(1, k2, name="b2")),
        meshes=(Mesh((0, 1), geo.vector, k, 0.0, "m", sl if count else None),),
    )
    return model, geo, sl, t


def static_solution(model, torque, moment_about_t=0.0, t=None):
    k = assembly.stiffness_matrix(model)
    basis = static.rigid_modes(k, model=model)
    f, _ = static.balanced_torque_load(model, basis, 0, torque, 1)
    if moment_about_t:
        f[3:6] += moment_about_t * t
    f = f + static.gap_load(model)
    return static.solve_static(k, f, basis=basis)


@pytest.mark.parametrize("count", [2, 5])
def test_tilted_pair_follows_the_uniform_foundation(count):
    """Kind: closed form (uniform elastic foundation of stiffness k/b per unit width over the
    face b, all of it in contact). Spur pair, k = 1e9 N/m, b = 40 mm, r_b1 = 37.6 mm, 500 N·m:

    * tilting stiffness: the driver free in tilt about t under a moment M about t tilts by
      θ = M/(k b²/12) and the load centroid moves to e = M/F, F = T/r_b1 (tol 1e-6: supports
      1e8 × stiffer than the tilting stiffness; translations do not couple with the tilt);
    * misalignment: the driver held in tilt, a separation difference f_ma = 10 µm across the
      face moves the centroid to e = −k f_ma b/(12 F) (towards the closer end);
    * the total mesh force stays T/r_b1 (tol 1e-9).
    """
    torque, k, b, moment = 500.0, 1.0e9, 0.04, 20.0
    model, geo, sl, t = tilted_pair(count, 0.0, k=k, b=b)
    q = static_solution(model, torque, moment, t)
    force = torque / abs(geo.lever_1)
    mesh = model.meshes[0]
    loads = static.slice_loads(model, q, mesh)
    assert static.mesh_forces(model, q)[0] == pytest.approx(force, rel=1e-9)
    assert q[3:6] @ t == pytest.approx(moment / (k * b**2 / 12.0), rel=1e-6)
    assert load_centroid(sl, loads) == pytest.approx(moment / force, rel=1e-6)
    assert open_slices(loads).size == 0

    fma = 10e-6
    model, geo, sl, t = tilted_pair(count, BIG, misalignment=fma, k=k, b=b)
    loads = static.slice_loads(model, static_solution(model, torque), model.meshes[0])
    assert loads.sum() == pytest.approx(force, rel=1e-9)
    assert load_centroid(sl, loads) == pytest.approx(-k * fma * b / (12.0 * force), rel=1e-6)


def test_single_point_has_no_tilting_stiffness_and_open_slices_are_flagged():
    """Kind: closed form. (1) With the driver free in tilt about t, the single-point element
    (and S = 1) leaves that tilt a zero-energy motion: SingularSupportError. (2) A
    misalignment larger than the mean approach F/k across half the face opens the slices at the
    +y end (linear uniform foundation: W(y) < 0 where f_ma y/b > F/k): they are reported."""
    for count in (0, 1):
        model, *_ = tilted_pair(count, 0.0)
        with pytest.raises(static.SingularSupportError, match="tilt"):
            static.rigid_modes(assembly.stiffness_matrix(model), model=model)
    torque, k, b = 50.0, 1.0e9, 0.04
    model, geo, sl, _ = tilted_pair(4, BIG, misalignment=10e-6, k=k, b=b)
    loads = static.slice_loads(model, static_solution(model, torque), model.meshes[0])
    mean_approach = torque / abs(geo.lever_1) / k
    expected = np.flatnonzero(10e-6 * sl.positions / b > mean_approach)
    assert expected.size > 0
    np.testing.assert_array_equal(open_slices(loads), expected)


def test_single_slice_reproduces_the_point_element():
    """Kind: regression against today's element (S = 1 ≡ k̄ DᵀD). Two-shaft helical
    model B4 (docs/validation.md §3): K̄, C, D rows and the static solution (500 N·m) of the
    single-point mesh and of a distributed mesh of one slice agree to 1e-10 relative."""
    model, info = examples.two_shaft_helical()
    me = model.meshes[0]
    geo = info["mesh_geometry"][0]
    c1 = np.asarray(model.nodes[me.nodes[0]].position)
    c2 = np.asarray(model.nodes[me.nodes[1]].position)
    sl = distributed_mesh(geo, c1, c2, 0.03, 1, crowning=4e-6, misalignment=7e-6)
    one = dataclasses.replace(model, meshes=(dataclasses.replace(me, damping=3e3, slices=sl),))
    ref = dataclasses.replace(model, meshes=(dataclasses.replace(me, damping=3e3),))
    a, r = assembly.assemble(one, 1.0, 1e-6), assembly.assemble(ref, 1.0, 1e-6)
    for x, y in ((a.stiffness, r.stiffness), (a.damping, r.damping),
                 (a.mesh_vectors, r.mesh_vectors)):
        assert abs(x - y).max() <= 1e-10 * abs(y).max()
    np.testing.assert_array_equal(a.mesh_stiffness, r.mesh_stiffness)
    np.testing.assert_array_equal(a.row_mesh, [0])
    qs = []
    for mod, mats in ((one, a), (ref, r)):
        basis = static.rigid_modes(mats.stiffness, model=mod)
        f, _ = static.balanced_torque_load(mod, basis, info["input"], 500.0, info["output"])
        qs.append(static.solve_static(mats.stiffness, f + static.gap_load(mod), basis=basis))
    np.testing.assert_allclose(qs[0], qs[1], rtol=0, atol=1e-10 * np.abs(qs[1]).max())
    assert static.mesh_forces(one, qs[0])[0] == pytest.approx(
        static.mesh_forces(ref, qs[1])[0], rel=1e-10)


def test_bevel_slices_keep_the_torsional_mesh_stiffness():
    """Kind: closed form. Bevel slices at cone distance R_m + ξ_s have the lever ratio
    λ_s = (R_m + ξ_s)/R_m (1e-12); with the shares w_s/Σ w λ² the torsional stiffness of the
    driver against the fixed gear is k̄ rm₁², that of the single point (1e-12), and a driver
    rotation giving the point approach δ gives every slice λ_s δ (the STE of a slice is λ_s
    times the mesh's, so a rigid rotation accommodates it exactly)."""
    geo, c1, c2, _ = bevel()
    k, b = 9e8, 0.03
    sl = distributed_mesh(geo, c1, c2, b, 4)
    rm = float(np.linalg.norm(geo.point))                      # apex at the origin
    np.testing.assert_allclose(sl.levers, (rm + sl.positions) / rm, rtol=1e-12)
    q = np.concatenate([np.zeros(3), geo.axis_1, np.zeros(6)])  # unit driver rotation
    kk = (sl.vectors.T * (k * sl.shares)) @ sl.vectors
    assert q @ kk @ q == pytest.approx(k * geo.lever_1**2, rel=1e-12)
    np.testing.assert_allclose(sl.vectors @ q, sl.levers * (geo.vector @ q), rtol=1e-12)
    assert sl.weights @ sl.levers**2 == pytest.approx(1.0 + b**2 / (12.0 * rm**2), rel=1e-12)
