"""Spiral bevel pairs through the ISO 10300-1 virtual cylindrical pair."""

import numpy as np
import pytest

from pipeline.gears.analytic import angle_span, default_angles, loaded_ste
from pipeline.gears.bevel import virtual_cylindrical_pair
from pipeline.gears.geometry import axes_intersection
from pipeline.gears.mesh_geometry import cylindrical_pair_geometry
from pipeline.gears.spec import GearPairSpec


def _bevel(shaft_deg=90.0, **kw):
    args = dict(kind="spiral_bevel", teeth=(19, 53), outer_transverse_module=4e-3,
                mean_spiral_angle=np.radians(35.0), shaft_angle=np.radians(shaft_deg),
                face_width=30e-3, profile_shift=(0.25, -0.25), bore_diameter=(0.03, 0.1))
    args.update(kw)
    return GearPairSpec(**args)


@pytest.mark.parametrize("shaft_deg", [90.0, 75.0])
def test_virtual_gear_parameters_iso10300(shaft_deg):
    """Standard's formulas (ISO 10300-1:2014 method B1 / ISO 23509), evaluated by hand here
    through the alternative routes the standard gives: d_m = d_e − b sin δ,
    m_mn = d_m cos β_m / z, z_v = z/cos δ, u_v = u cos δ₁/cos δ₂ (= u² at Σ = 90°),
    α_vt, p_vet, g_vα, ε_vα, ε_vβ, ε_vγ = √(ε_vα² + ε_vβ²); tolerance 1e-9 relative. The
    contact ratio of the virtual helical pair through the cylindrical geometry code agrees."""
    spec = _bevel(shaft_deg)
    v = virtual_cylindrical_pair(spec)
    z1, z2 = spec.teeth
    sig, bm, an, b, met = (spec.shaft_angle, spec.mean_spiral_angle, spec.normal_pressure_angle,
                           spec.face_width, spec.outer_transverse_module)
    u = z2 / z1
    d1 = np.arctan(np.sin(sig) / (u + np.cos(sig)))
    d2 = sig - d1
    assert v.pitch_angles == pytest.approx((d1, d2), rel=1e-12)
    de1, de2 = z1 * met, z2 * met
    dm1, dm2 = de1 - b * np.sin(d1), de2 - b * np.sin(d2)
    assert v.mean_pitch_diameters == pytest.approx((dm1, dm2), rel=1e-9)
    mmn = dm1 * np.cos(bm) / z1
    assert v.mean_normal_module == pytest.approx(mmn, rel=1e-9)
    zv = (z1 / np.cos(d1), z2 / np.cos(d2))
    assert v.virtual_teeth == pytest.approx(zv, rel=1e-12)
    assert v.virtual_gear_ratio == pytest.approx(u * np.cos(d1) / np.cos(d2), rel=1e-12)
    if shaft_deg == 90.0:
        assert v.virtual_gear_ratio == pytest.approx(u**2, rel=1e-12)
    dv = (dm1 / np.cos(d1), dm2 / np.cos(d2))
    assert v.virtual_diameters == pytest.approx(dv, rel=1e-9)
    avt = np.arctan(np.tan(an) / np.cos(bm))
    assert v.transverse_pressure_angle == pytest.approx(avt, rel=1e-12)
    dvb = (dv[0] * np.cos(avt), dv[1] * np.cos(avt))
    dva = (dv[0] + 2 * 1.25 * mmn, dv[1] + 2 * 0.75 * mmn)
    av = 0.5 * (dv[0] + dv[1])
    pvet = np.pi * mmn * np.cos(avt) / np.cos(bm)
    gva = 0.5 * (np.sqrt(dva[0] ** 2 - dvb[0] ** 2) + np.sqrt(dva[1] ** 2 - dvb[1] ** 2)) \
        - av * np.sin(avt)
    assert v.path_of_contact == pytest.approx(gva, rel=1e-9)
    eva, evb = gva / pvet, b * np.sin(bm) / (np.pi * mmn)
    assert v.transverse_contact_ratio == pytest.approx(eva, rel=1e-9)
    assert v.overlap_ratio == pytest.approx(evb, rel=1e-9)
    assert v.total_contact_ratio == pytest.approx(np.hypot(eva, evb), rel=1e-9)
    assert v.base_helix_angle == pytest.approx(np.arcsin(np.sin(bm) * np.cos(an)), rel=1e-12)
    zvn1 = zv[0] / (np.cos(v.base_helix_angle) ** 2 * np.cos(bm))
    assert v.virtual_normal_teeth[0] == pytest.approx(zvn1, rel=1e-12)
    g = cylindrical_pair_geometry(v.spec)
    assert g.transverse_contact_ratio == pytest.approx(eva, rel=1e-9)
    assert g.centre_distance == pytest.approx(av, rel=1e-9)


def test_bevel_ste_at_mean_radius():
    """Closed-form conversions (eq. 3 of the source paper): the bevel STE at rm₁ is the
    virtual pair's STE along its transverse line of action over cos α_vt, with virtual torque
    T r_v1/rm₁ and angle θ₁ rm₁/r_v1; pair loads sum to T/rm₁; period 2π/z₁ (1e-9)."""
    spec = _bevel()
    v = virtual_cylindrical_pair(spec)
    assert angle_span(spec) == pytest.approx(2 * np.pi / 19)
    angles = default_angles(spec, 64)
    res = loaded_ste(spec, [150.0, 300.0], angles)
    rm1, rv1 = v.mean_radius_1, v.reference_radius_1
    assert res.reference_radius == pytest.approx(rm1)
    virt = loaded_ste(v.spec, np.array([150.0, 300.0]) * rv1 / rm1, angles * rm1 / rv1)
    np.testing.assert_allclose(res.ste, virt.ste / np.cos(v.transverse_pressure_angle),
                               rtol=1e-9)
    np.testing.assert_allclose(res.pair_load.sum(axis=-1),
                               np.broadcast_to((res.torques / rm1)[:, None], res.ste.shape),
                               rtol=1e-9)
    shifted = loaded_ste(spec, [150.0], angles + 2 * np.pi / 19)
    np.testing.assert_allclose(shifted.ste[0], res.ste[0], rtol=1e-9)
    assert np.all(res.ste > 0)


def test_bevel_bad_input():
    """Bad input: missing bevel parameters, face width beyond the cone, profile shifts that
    do not cancel."""
    with pytest.raises(ValueError, match="outer_transverse_module"):
        GearPairSpec(kind="spiral_bevel", teeth=(19, 53), face_width=0.03,
                     mean_spiral_angle=0.6, shaft_angle=np.pi / 2)
    with pytest.raises(ValueError, match="too large"):
        virtual_cylindrical_pair(_bevel(face_width=0.09))
    with pytest.raises(ValueError, match="opposite"):
        virtual_cylindrical_pair(_bevel(profile_shift=(0.3, 0.0)))


def test_bevel_pitch_errors_period_one_revolution():
    """Closed form (periodicity): with pinion pitch errors the bevel STE repeats after one
    pinion revolution (1e-15 m) but not after one mesh period; the errors are indexed by the
    real tooth numbers although the virtual pair has non-integer z_v."""
    f_pt = tuple(np.random.default_rng(1).normal(0.0, 2e-6, 19))
    from pipeline.gears.spec import MicroGeometry

    spec = _bevel(micro=(MicroGeometry(pitch_errors=f_pt), MicroGeometry()))
    assert angle_span(spec) == pytest.approx(2 * np.pi)
    angles = default_angles(spec, 16)
    res = loaded_ste(spec, [200.0], angles)
    again = loaded_ste(spec, [200.0], angles + 2 * np.pi)
    np.testing.assert_allclose(again.ste, res.ste, atol=1e-15)
    one_mesh = loaded_ste(spec, [200.0], angles + 2 * np.pi / 19)
    assert np.max(np.abs(one_mesh.ste - res.ste)) > 1e-7


def test_bevel_pitch_errors_when_virtual_teeth_are_whole():
    """Regression: 12/16 teeth at Σ = 90° give cos δ₁ = 0.8 and a whole virtual tooth number
    z_v1 = 15; the 12 pitch errors of the real pinion must still be accepted (they index the
    real teeth, ``GearPairSpec.error_teeth``), and the STE repeats after one revolution."""
    from pipeline.gears.spec import MicroGeometry

    f_pt = tuple(np.random.default_rng(2).normal(0.0, 2e-6, 12))
    spec = _bevel(teeth=(12, 16), face_width=12e-3, profile_shift=(0.0, 0.0),
                  micro=(MicroGeometry(pitch_errors=f_pt), MicroGeometry()))
    virt = virtual_cylindrical_pair(spec)
    assert virt.virtual_teeth[0] == pytest.approx(15.0, rel=1e-12)
    assert virt.spec.error_teeth == (12, 16)
    angles = default_angles(spec, 16)
    res = loaded_ste(spec, [50.0], angles)
    again = loaded_ste(spec, [50.0], angles + 2 * np.pi)
    np.testing.assert_allclose(again.ste, res.ste, atol=1e-15)
    with pytest.raises(ValueError, match="one per tooth"):
        _bevel(teeth=(12, 16), micro=(MicroGeometry(pitch_errors=f_pt[:11]), MicroGeometry()))


def test_bevel_apex_is_the_closest_approach_of_the_axes():
    """Kind: closed form. Axes through a known apex A at Σ = 75° (given by off-apex points and
    non-unit directions) give A and a zero gap (1e-15 m); moving the second axis by h along
    n = a₁ × a₂/|a₁ × a₂| gives A + h n/2 and the gap h (1e-15 m); parallel axes are refused."""
    apex = np.array([0.1, -0.2, 0.05])
    a1 = np.array([1.0, 0.2, 0.0]) / np.linalg.norm([1.0, 0.2, 0.0])
    sigma = np.radians(75.0)
    ortho = np.cross(a1, [0.0, 0.0, 1.0])
    a2 = np.cos(sigma) * a1 + np.sin(sigma) * ortho / np.linalg.norm(ortho)
    p1, p2 = apex + 0.3 * a1, apex - 0.7 * a2
    got, gap = axes_intersection(p1, 2.0 * a1, p2, 0.5 * a2)
    np.testing.assert_allclose(got, apex, rtol=0, atol=1e-15)
    assert gap < 1e-15
    n = np.cross(a1, a2) / np.linalg.norm(np.cross(a1, a2))
    got, gap = axes_intersection(p1, a1, p2 + 2e-3 * n, a2)
    np.testing.assert_allclose(got, apex + 1e-3 * n, rtol=0, atol=1e-15)
    assert gap == pytest.approx(2e-3, abs=1e-15)
    with pytest.raises(ValueError, match="parallel"):
        axes_intersection(p1, a1, p2, -3.0 * a1)
