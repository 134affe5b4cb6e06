"""Gear geometry against closed forms (ISO 21771) and the rack-generation construction."""

import numpy as np
import pytest

from pipeline.gears.errors import (
    ContactRatioError,
    GearGeometryError,
    InterferenceError,
    PointedToothError,
    UndercutError,
)
from pipeline.gears.geometry import inverse_involute, involute
from pipeline.gears.mesh_geometry import cylindrical_pair_geometry
from pipeline.gears.profile import fillet_curve, flank_envelope, tooth_profile
from pipeline.gears.spec import GearPairSpec

A20 = np.radians(20.0)


def _closed_form_ratios(z1, z2, m, alpha_n, beta, x1, x2, b, ha=1.0):
    """ISO 21771 closed forms, written independently of the package."""
    at = np.arctan(np.tan(alpha_n) / np.cos(beta))
    mt = m / np.cos(beta)
    r1, r2 = z1 * mt / 2, z2 * mt / 2
    rb1, rb2 = r1 * np.cos(at), r2 * np.cos(at)
    ra1, ra2 = r1 + (ha + x1) * m, r2 + (ha + x2) * m
    inv_wt = np.tan(at) - at + 2 * np.tan(alpha_n) * (x1 + x2) / (z1 + z2)
    awt = inverse_involute(inv_wt)
    aw = (rb1 + rb2) / np.cos(awt)
    g = np.sqrt(ra1**2 - rb1**2) + np.sqrt(ra2**2 - rb2**2) - aw * np.sin(awt)
    pbt = np.pi * mt * np.cos(at)
    return g / pbt, b * np.sin(beta) / (np.pi * m), aw, pbt, g


@pytest.mark.parametrize("z1, z2, m, beta_deg, x1, x2, b", [
    (16, 48, 3.175e-3, 0, 0.0, 0.0, 16e-3),
    (20, 40, 3e-3, 0, 0.0, 0.0, 23e-3),
    (19, 48, 3.2e-3, 0, 0.0, 0.0, 16e-3),
    (28, 28, 3.175e-3, 0, 0.0, 0.0, 6.35e-3),
    (17, 53, 2.5e-3, 0, 0.3, -0.1, 20e-3),
    (23, 61, 3e-3, 20, 0.2, 0.1, 30e-3),
])
def test_contact_ratios_closed_form(z1, z2, m, beta_deg, x1, x2, b):
    """Closed form (ISO 21771 path of contact, base pitch, ε_α, ε_β, a_w); tolerance 1e-6."""
    beta = np.radians(beta_deg)
    spec = GearPairSpec(kind="helical" if beta_deg else "spur", teeth=(z1, z2),
                        normal_module=m, helix_angle=beta, profile_shift=(x1, x2),
                        face_width=b)
    g = cylindrical_pair_geometry(spec)
    ea, eb, aw, pbt, ga = _closed_form_ratios(z1, z2, m, A20, beta, x1, x2, b)
    assert g.transverse_contact_ratio == pytest.approx(ea, rel=1e-6)
    assert g.overlap_ratio == pytest.approx(eb, rel=1e-6, abs=1e-12)
    assert g.centre_distance == pytest.approx(aw, rel=1e-6)
    assert g.base_pitch == pytest.approx(pbt, rel=1e-6)
    assert g.path_of_contact == pytest.approx(ga, rel=1e-6)
    assert g.roll_pitch == pytest.approx(g.pinion.base_radius * np.tan(g.working_pressure_angle),
                                         rel=1e-12)


def test_contact_ratio_published_cases():
    """Values of docs/validation.md §5 (independent script [C]) for cases B–E; 1e-4."""
    for (z1, z2, m, b), ref in zip(
        [(16, 48, 3.175e-3, 16e-3), (20, 40, 3e-3, 23e-3), (19, 48, 3.2e-3, 16e-3),
         (28, 28, 3.175e-3, 6.35e-3)], [1.6231, 1.6352, 1.6456, 1.6380], strict=True):
        g = cylindrical_pair_geometry(GearPairSpec(teeth=(z1, z2), normal_module=m,
                                                   face_width=b))
        assert g.transverse_contact_ratio == pytest.approx(ref, abs=1e-4)


@pytest.mark.parametrize("z, x, beta_deg", [(20, 0.0, 0), (33, 0.4, 0), (25, -0.2, 15)])
def test_radii_and_thickness_closed_form(z, x, beta_deg):
    """Closed forms (ISO 21771): r, r_b, r_a, r_f, s = m_n(π/2 + 2x tan α_n)/cos β at r,
    thickness s(r) = 2r(s/(2r) + inv α_t − inv α_r); tolerance 1e-9 relative."""
    m, beta = 2e-3, np.radians(beta_deg)
    p = tooth_profile(z, m, A20, beta, x)
    at = np.arctan(np.tan(A20) / np.cos(beta))
    r = z * m / (2 * np.cos(beta))
    assert p.reference_radius == pytest.approx(r, rel=1e-12)
    assert p.base_radius == pytest.approx(r * np.cos(at), rel=1e-12)
    assert p.tip_radius == pytest.approx(r + (1 + x) * m, rel=1e-12)
    assert p.root_radius == pytest.approx(r + (x - 1.25) * m, rel=1e-12)
    s_ref = m * (np.pi / 2 + 2 * x * np.tan(A20)) / np.cos(beta)
    assert p.thickness(r) == pytest.approx(s_ref, rel=1e-9)
    rr = np.linspace(max(p.form_radius, p.base_radius) * 1.0001, p.tip_radius, 7)
    ar = np.arccos(p.base_radius / rr)
    expect = 2 * rr * (s_ref / (2 * r) + involute(at) - involute(ar))
    np.testing.assert_allclose(p.thickness(rr), expect, rtol=1e-9)


@pytest.mark.parametrize("z, x", [(20, 0.0), (48, 0.0), (30, 0.5), (26, -0.3)])
def test_rack_generation_reproduces_involute_and_fillet_joins(z, x):
    """Second construction: the envelope of the straight tool flank (Willis) equals the
    closed-form involute ψ_b − inv α_r to 1e-12 rad, and the trochoidal fillet joins the involute
    at the form radius (continuity of ψ, 1e-9 rad)."""
    m = 3e-3
    p = tooth_profile(z, m, A20, 0.0, x)
    r_e, psi_e = flank_envelope(z, m, A20, 0.0, x, tip_radius=p.tip_radius)
    ok = r_e > p.form_radius * 1.0000001
    expect = p.base_half_angle - involute(np.arccos(p.base_radius / r_e[ok]))
    np.testing.assert_allclose(psi_e[ok], expect, atol=1e-12)
    r_f, psi_f = fillet_curve(z, m, A20, 0.0, x)
    assert r_f[0] == pytest.approx(p.root_radius, rel=1e-12)
    assert psi_f[0] == pytest.approx(p.root_half_angle, abs=1e-12)
    assert r_f[-1] == pytest.approx(p.form_radius, rel=1e-9)
    assert psi_f[-1] == pytest.approx(float(p.half_angle(p.form_radius)), abs=1e-9)
    y, xx = p.centreline_coordinates()
    assert np.all(np.diff(y) > 0)


def test_undercut_limit_and_root_vs_base():
    """Closed forms: with h_fP = 1.25, ρ_fP = 0.38 the straight tool flank ends
    h = 1.25 − 0.38(1 − sin α) below the datum line, so (x = 0) undercut iff z < 2h/sin²α;
    r_f > r_b iff z > 2.5/(1 − cos α) (switch between z = 41 and 42 with the standard rack)."""
    h = 1.25 - 0.38 * (1 - np.sin(A20))
    z_lim = 2 * h / np.sin(A20) ** 2
    for z in range(10, 30):
        assert tooth_profile(z, 1e-3, A20).undercut == (z < z_lim)
    for z in (41, 42):
        p = tooth_profile(z, 1e-3, A20)
        assert (p.root_radius > p.base_radius) == (z >= 42)


def test_bad_geometry_raises_clear_errors():
    """Bad input: undercut into the active profile, pointed teeth, interference, ε < 1."""
    with pytest.raises(UndercutError, match="undercut"):
        cylindrical_pair_geometry(GearPairSpec(teeth=(9, 60), normal_module=2e-3,
                                               face_width=0.02))
    with pytest.raises(PointedToothError, match="pointed"):
        tooth_profile(12, 2e-3, A20, profile_shift=1.0, addendum_coefficient=1.0)
    with pytest.raises(InterferenceError, match="tight-mesh"):
        cylindrical_pair_geometry(GearPairSpec(teeth=(20, 40), normal_module=2e-3,
                                               face_width=0.02, centre_distance=0.0595))
    with pytest.raises(InterferenceError, match="tip/fillet interference"):
        cylindrical_pair_geometry(GearPairSpec(teeth=(30, 100), normal_module=2e-3,
                                               face_width=0.02, addendum_coefficient=(1.0, 1.15)))
    with pytest.raises(InterferenceError, match="tip/root clearance"):
        cylindrical_pair_geometry(GearPairSpec(teeth=(30, 100), normal_module=2e-3,
                                               face_width=0.02, addendum_coefficient=(1.3, 1.0),
                                               dedendum_coefficient=(1.25, 1.25)))
    with pytest.raises(ContactRatioError, match="< 1"):
        cylindrical_pair_geometry(GearPairSpec(teeth=(20, 40), normal_module=2e-3,
                                               face_width=0.02,
                                               addendum_coefficient=(0.5, 0.5)))
    with pytest.raises(GearGeometryError, match="tool tip radius"):
        tooth_profile(20, 2e-3, A20, tip_radius_coefficient=0.6)
    with pytest.raises(ValueError, match="kind"):
        GearPairSpec(teeth=(20, 40), normal_module=2e-3, face_width=0.02, kind="worm")
    for err in (UndercutError, PointedToothError, InterferenceError, ContactRatioError):
        assert issubclass(err, ValueError)
