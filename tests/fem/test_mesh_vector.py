"""Tests of the mesh-coupling vector D (docs/mesh-vector.md §1, §2, §3, §4)."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.fem.mesh_vector import (
    bevel_mesh,
    bevel_thrust_case,
    cylindrical_mesh,
)
from pipeline.gears.geometry import bevel_pitch_angles

AN = np.radians(20.0)


def rigid_motions(c1, c2):
    """The 6 rigid motions of the pair (3 translations, 3 rotations about axes through 0)."""
    out = []
    for e in np.eye(3):
        out.append(np.concatenate([e, 0 * e, e, 0 * e]))
    for a in np.eye(3):
        out.append(np.concatenate([np.cross(a, c1), a, np.cross(a, c2), a]))
    return np.array(out)


def helical(phi_deg=37.0, beta_deg=25.0, r1=0.05, r2=0.08, sense=1, flank="drive", hand="right"):
    beta = np.radians(beta_deg)
    at = np.arctan(np.tan(AN) / np.cos(beta))
    bb = np.arcsin(np.sin(beta) * np.cos(AN))
    phi = np.radians(phi_deg)
    c1 = np.array([0.01, -0.02, 0.03])
    c2 = c1 + (r1 + r2) * np.array([np.cos(phi), np.sin(phi), 0.0])
    geo = cylindrical_mesh(c1, c2, [0, 0, 1], [0, 0, 1], r1, r2, at, bb, sense, flank,
                           hand if beta_deg else None)
    return geo, c1, c2, at, bb, beta


def bevel(s=1, sigma_deg=90.0, sense=1, flank="drive"):
    sig = np.radians(sigma_deg)
    a2 = np.array([np.cos(sig), np.sin(sig), 0.0])
    c1 = 0.11 * np.array([1.0, 0, 0])  # nodes offset from the perpendicular feet
    c2 = 0.31 * a2
    geo = bevel_mesh([0, 0, 0], [1, 0, 0], a2, 19, 71, 0.15, AN, np.radians(35.0), s, c1, c2,
                     sense, flank)
    return geo, c1, c2, a2


def test_rigid_motions_helical_and_flipped_sign_fails():
    """Kind: closed form (rigid-body invariance, docs/mesh-vector.md §4). D annihilates the 6 rigid
    motions to 1e-12 (helical, φ = 37°, β = 25°, αn = 20°); flipping the sign of the wheel's
    rotations (the ROSS convention bug, docs/mesh-vector.md §5) must fail (0.204 for
    unit D)."""
    geo, c1, c2, *_ = helical()
    q = rigid_motions(c1, c2)
    assert np.max(np.abs(q @ geo.vector)) < 1e-12
    flipped = geo.vector.copy()
    flipped[9:12] *= -1.0
    assert np.max(np.abs(q @ flipped)) > 0.1


@pytest.mark.parametrize("s", [1, -1])
@pytest.mark.parametrize("sigma_deg", [90.0, 75.0])
def test_rigid_motions_bevel_and_flipped_sign_fails(s, sigma_deg):
    """Kind: closed form (rigid-body invariance). Bevel z = 19/71, Σ = 90° and 75°, both thrust
    cases, nodes off the perpendicular feet: |D q_rigid| < 1e-12; sign-flipped wheel rotations
    give a large residual."""
    geo, c1, c2, _ = bevel(s, sigma_deg)
    q = rigid_motions(c1, c2)
    assert np.max(np.abs(q @ geo.vector)) < 1e-12
    flipped = geo.vector.copy()
    flipped[9:12] *= -1.0
    assert np.max(np.abs(q @ flipped)) > 0.05


@pytest.mark.parametrize("sense", [1, -1])
@pytest.mark.parametrize("flank", ["drive", "coast"])
def test_cylindrical_kinematic_rotation_and_pinion_spin(sense, flank):
    """Kind: closed form (eq. 2). θ₂ = −(R₁/R₂)θ₁ about z gives δ = 0 (1e-12); a driver
    rotation θ about σa₁ (σ = drive sense × flank) gives δ = r_b1 θ; the unit-normal form of D
    has torsional lever r_b1 cos βb = 0.0425825 m (docs/mesh-vector.md §4, R₁ = 0.05 m)."""
    geo, c1, c2, at, bb, _ = helical(sense=sense, flank=flank)
    d = geo.vector
    sig = sense * (1 if flank == "drive" else -1)
    z = np.array([0, 0, 1.0])
    q = np.concatenate([0 * z, z, 0 * z, -(0.05 / 0.08) * z])
    assert abs(d @ q) < 1e-12
    assert geo.ratio == pytest.approx(-0.05 / 0.08, rel=1e-14)
    rb1 = 0.05 * np.cos(at)
    q1 = np.concatenate([0 * z, sig * z, 0 * z, 0 * z])
    assert d @ q1 == pytest.approx(rb1, rel=1e-13)
    assert abs(d[5]) * np.cos(bb) == pytest.approx(0.0425825, abs=5e-8)
    # the same pair with the wheel's axis vector reversed: same D, ratio about a₂ = +R₁/R₂
    geo2 = cylindrical_mesh(c1, c2, z, -z, 0.05, 0.08, at, bb, sense, flank, "right")
    np.testing.assert_allclose(geo2.vector, d, atol=1e-15)
    assert geo2.ratio == pytest.approx(0.05 / 0.08, rel=1e-14)


def test_helical_force_split():
    """Kind: closed form (ISO 21771 / textbook force split). Per unit normal load the driver
    sees (t, r, a) = (cos αn cos β, sin αn, cos αn sin β) = (0.85165, 0.34202, 0.39713) for
    β = 25° (docs/mesh-vector.md §4); Fr = Ft tan αt and Fa = Ft tan β to 1e-12; the wheel's
    components are equal and opposite (axial sign flips, both axes along +z)."""
    geo, *_ , at, bb, beta = helical()
    np.testing.assert_allclose(
        [geo.tangential_1, geo.radial_1, abs(geo.axial_1)], [0.85165, 0.34202, 0.39713], atol=5e-6
    )
    assert geo.radial_1 == pytest.approx(geo.tangential_1 * np.tan(at), rel=1e-12)
    assert abs(geo.axial_1) == pytest.approx(geo.tangential_1 * np.tan(beta), rel=1e-12)
    assert geo.tangential_2 == pytest.approx(geo.tangential_1, rel=1e-14)
    assert geo.radial_2 == pytest.approx(geo.radial_1, rel=1e-14)
    assert geo.axial_2 == pytest.approx(-geo.axial_1, rel=1e-14)
    assert geo.normal_per_load == pytest.approx(1.0 / np.cos(bb), rel=1e-14)


@pytest.mark.parametrize("sense", [1, -1])
@pytest.mark.parametrize("hand", ["right", "left"])
def test_helical_normal_perpendicular_to_tooth_line(sense, hand):
    """Kind: closed form (geometry). The contact normal is perpendicular to the helix on the
    pitch cylinder (tangent sin β e_t + hand·cos β a for a helix advancing along +a when
    turning positively about a for right hand); a wrong hand sign gives n·t = ±sin 2β cos αn."""
    geo, c1, c2, at, bb, beta = helical(sense=sense, hand=hand)
    a = np.array([0, 0, 1.0])
    ec = (c2 - c1) / np.linalg.norm(c2 - c1)
    et = np.cross(a, ec)
    h = 1 if hand == "right" else -1
    tooth = np.sin(beta) * et * h + np.cos(beta) * a
    assert abs(geo.normal @ tooth) < 1e-14


def test_cylindrical_frame_invariance():
    """Kind: closed form (objectivity). Rotating the whole pair by an arbitrary rotation Q
    rotates each 3-block of D by Q (1e-14)."""
    rng = np.random.default_rng(1)
    q_mat, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    geo, c1, c2, at, bb, _ = helical()
    z = np.array([0, 0, 1.0])
    rot = cylindrical_mesh(q_mat @ c1, q_mat @ c2, q_mat @ z, q_mat @ z, 0.05, 0.08, at, bb, 1,
                           "drive", "right")
    expected = np.concatenate([q_mat @ b for b in geo.vector.reshape(4, 3)])
    np.testing.assert_allclose(rot.vector, expected, atol=1e-14)
    # the rigid-motion test also holds in the rotated frame
    assert np.max(np.abs(rigid_motions(q_mat @ c1, q_mat @ c2) @ rot.vector)) < 1e-12


def test_cylindrical_rejects_wrong_centre_distance():
    """Kind: input check. R₁ + R₂ ≠ centre distance is reported."""
    with pytest.raises(ValueError, match="do not mesh"):
        cylindrical_mesh([0, 0, 0], [0.2, 0, 0], [0, 0, 1], [0, 0, 1], 0.05, 0.08, 0.35)


@pytest.mark.parametrize(
    ("s", "axial", "radial"), [(1, -0.43225, 0.46973), (-1, 0.60908, 0.19106)]
)
def test_bevel_gleason_force_split(s, axial, radial):
    """Kind: published formula + reference numbers (Gleason / ISO 10300 / AGMA 2005 bevel
    forces; docs/mesh-vector.md §4: z = 19/71, αn = 20°, βm = 35°, Σ = 90°, Rm = 0.15 m). Per unit
    normal load the pinion axial/radial components are the tabulated values (5e-6) and equal the
    formulas W_a = (W_t/cos βm)(tan αn sin δ₁ ∓ sin βm cos δ₁), W_r = (W_t/cos βm)(tan αn cos δ₁
    ± sin βm sin δ₁) to 1e-12; for Σ = 90° the gear axial equals the pinion radial."""
    geo, *_ = bevel(s)
    assert geo.axial_1 == pytest.approx(axial, abs=5e-6)
    assert geo.radial_1 == pytest.approx(radial, abs=5e-6)
    an, bm = AN, np.radians(35.0)
    d1, _ = bevel_pitch_angles(19, 71, np.pi / 2)
    wt = geo.tangential_1
    assert wt == pytest.approx(np.cos(an) * np.cos(bm), rel=1e-14)
    wa = wt / np.cos(bm) * (np.tan(an) * np.sin(d1) - s * np.sin(bm) * np.cos(d1))
    wr = wt / np.cos(bm) * (np.tan(an) * np.cos(d1) + s * np.sin(bm) * np.sin(d1))
    assert geo.axial_1 == pytest.approx(wa, rel=1e-12)
    assert geo.radial_1 == pytest.approx(wr, rel=1e-12)
    assert geo.axial_2 == pytest.approx(geo.radial_1, rel=1e-12)
    assert geo.radial_2 == pytest.approx(geo.axial_1, rel=1e-12)


@pytest.mark.parametrize("sigma_deg", [90.0, 75.0])
@pytest.mark.parametrize("sense", [1, -1])
def test_bevel_kinematics_torque_ratio_and_pinion_spin(sigma_deg, sense):
    """Kind: closed form. The kinematic rotation θ₂ = ratio·θ₁ about a₂ gives δ = 0 (1e-12),
    |ratio| = z₁/z₂; a pinion spin θ about σa₁ gives δ = rm₁ θ (rm₁ = Rm sin δ₁); the torque
    ratio |T₂/T₁| = |lever₂/lever₁| = z₂/z₁ = 3.7368 (docs/mesh-vector.md §4)."""
    geo, c1, c2, a2 = bevel(1, sigma_deg, sense)
    a1 = np.array([1.0, 0, 0])
    q = np.concatenate([0 * a1, a1, 0 * a1, geo.ratio * a2])
    assert abs(geo.vector @ q) < 1e-12
    assert abs(geo.ratio) == pytest.approx(19 / 71, rel=1e-12)
    d1, _ = bevel_pitch_angles(19, 71, np.radians(sigma_deg))
    spin = np.concatenate([0 * a1, sense * a1, 0 * a1, 0 * a1])
    assert geo.vector @ spin == pytest.approx(0.15 * np.sin(d1), rel=1e-13)
    ratio = abs(geo.lever_2 / geo.lever_1)
    assert ratio == pytest.approx(71 / 19, rel=1e-12)
    assert round(ratio, 4) == 3.7368


@pytest.mark.parametrize("hand", ["right", "left"])
@pytest.mark.parametrize("sense", [1, -1])
@pytest.mark.parametrize("flank", ["drive", "coast"])
def test_bevel_hand_rule_normal_perpendicular_to_tooth(hand, sense, flank):
    """Kind: closed form (geometry). With s from bevel_thrust_case, n is perpendicular to the
    spiral tooth line on the pitch cone at P (tangent cos βm g + hand·sin βm e_t1, a right-hand
    tooth curving clockwise outwards seen from the face) to 1e-14, on both flanks; a pinion
    rotation about σa₁ (σ = sense × flank) gives δ = rm₁θ; right-hand pinion turning
    counter-clockwise seen from the back (sense = +1) thrusts away from the apex (s = −1)."""
    s = bevel_thrust_case(hand, sense, flank)
    geo, *_ = bevel(s, 90.0, sense, flank)
    sig = sense * (1 if flank == "drive" else -1)
    spin = np.concatenate([[0, 0, 0], [sig, 0, 0], [0, 0, 0], [0, 0, 0]])
    assert geo.vector @ spin == pytest.approx(geo.lever_1 * sig, rel=1e-14)
    assert geo.vector @ spin > 0
    d1, _ = bevel_pitch_angles(19, 71, np.pi / 2)
    g = np.array([np.cos(d1), np.sin(d1), 0.0])
    h = 1 if hand == "right" else -1
    bm = np.radians(35.0)
    tooth = np.cos(bm) * g + h * np.sin(bm) * np.array([0, 0, 1.0])
    assert abs(geo.normal @ tooth) < 1e-14
    if hand == "right" and sense == 1 and flank == "drive":
        assert s == -1 and geo.axial_1 > 0
