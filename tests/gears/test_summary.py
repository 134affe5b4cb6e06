"""Gear and mesh summary (pipeline.gears.summary) against hand values and the model itself."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.gears.analytic import loaded_ste
from pipeline.gears.bevel import virtual_cylindrical_pair
from pipeline.gears.mesh_geometry import cylindrical_pair_geometry
from pipeline.gears.spec import GearPairSpec
from pipeline.gears.summary import (
    format_summary,
    pair_summary,
    summary_from_variables,
    summary_variables,
)
from pipeline.study.cases import prepare_study
from pipeline.study.slices import ste_slice
from pipeline.study.ste_inputs import ste_inputs

A20 = math.radians(20.0)


def _spur(**kw):
    return GearPairSpec(teeth=(20, 40), normal_module=5e-3, face_width=50e-3, **kw)


def test_textbook_spur_pair():
    """Closed form (ISO 21771, hand values of the module docstring), z = 20/40, m = 5 mm,
    α = 20°, x = 0: d, d_a, d_f, d_b, a, α_wt to 1e-12 relative; ε_α to 1e-12 against the
    formula written out here and to 5e-5 against the rounded hand value 1.6352."""
    s = pair_summary(_spur(), ("p", "w"))
    g1, g2 = s.gears
    c = math.cos(A20)
    for got, want in ((g1.reference_diameter, 0.100), (g2.reference_diameter, 0.200),
                      (g1.tip_diameter, 0.110), (g2.tip_diameter, 0.210),
                      (g1.root_diameter, 0.0875), (g2.root_diameter, 0.1875),
                      (g1.base_diameter, 0.100 * c), (g2.base_diameter, 0.200 * c),
                      (s.centre_distance, 0.150), (s.working_pressure_angle, A20)):
        assert got == pytest.approx(want, rel=1e-12)
    g = (math.sqrt(0.055**2 - (0.05 * c) ** 2) + math.sqrt(0.105**2 - (0.1 * c) ** 2)
         - 0.150 * math.sin(A20))
    eps = g / (math.pi * 5e-3 * c)
    assert s.transverse_contact_ratio == pytest.approx(eps, rel=1e-12)
    assert s.transverse_contact_ratio == pytest.approx(1.6352, abs=5e-5)
    assert s.overlap_ratio == 0.0 and s.total_contact_ratio == s.transverse_contact_ratio
    assert (g1.name, g1.teeth, g2.teeth, s.bevel) == ("p", 20, 40, None)


def test_profile_shift_moves_diameters_and_centre_distance():
    """Closed form, x = +0.3/−0.1: d_a = d + 2(1 + x)m, d_f = d − 2(1.25 − x)m, and
    a_w = (d_b1 + d_b2)/(2 cos α_wt) with inv α_wt = inv α + 2 tan α (x₁ + x₂)/(z₁ + z₂)
    (α_wt by a bisection written here), 1e-10 relative."""
    s = pair_summary(_spur(profile_shift=(0.3, -0.1)))
    assert s.gears[0].tip_diameter == pytest.approx(0.100 + 2 * 1.3 * 5e-3, rel=1e-12)
    assert s.gears[1].root_diameter == pytest.approx(0.200 - 2 * 1.35 * 5e-3, rel=1e-12)
    target = math.tan(A20) - A20 + 2 * math.tan(A20) * 0.2 / 60
    lo, hi = 0.1, 0.6
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if math.tan(mid) - mid < target else (lo, mid)
    assert s.working_pressure_angle == pytest.approx(lo, rel=1e-10)
    assert s.centre_distance == pytest.approx(0.15 * math.cos(A20) / math.cos(lo), rel=1e-10)


def test_helical_pair():
    """Closed form, β = 15°, b = 50 mm: d = z m_n / cos β, α_t = arctan(tan α_n / cos β),
    ε_β = b sin β / (π m_n) = 0.82385 (hand value, 5e-6), ε_γ = ε_α + ε_β (1e-12)."""
    beta = math.radians(15.0)
    s = pair_summary(_spur(kind="helical", helix_angle=beta))
    assert s.gears[0].reference_diameter == pytest.approx(0.1 / math.cos(beta), rel=1e-12)
    at = math.atan(math.tan(A20) / math.cos(beta))
    assert s.transverse_pressure_angle == pytest.approx(at, rel=1e-12)
    assert s.gears[1].base_diameter == pytest.approx(0.2 / math.cos(beta) * math.cos(at),
                                                     rel=1e-12)
    assert s.overlap_ratio == pytest.approx(0.05 * math.sin(beta) / (math.pi * 5e-3),
                                            rel=1e-12)
    assert s.overlap_ratio == pytest.approx(0.82385, abs=5e-6)
    assert s.total_contact_ratio == pytest.approx(s.transverse_contact_ratio + s.overlap_ratio,
                                                  rel=1e-12)


def test_bevel_pair_cone_data():
    """Closed form (ISO 23509), z = 20/40, Σ = 90°, m_et = 5 mm, b = 30 mm: tan δ₁ = 1/2,
    R_e = 50 √5 mm, R_m = R_e − 15 mm, d_m = d_e R_m/R_e, z_v = z/cos δ, R_m cos δ,
    d_am = d_m + 2 m_mn cos δ (1e-12 relative)."""
    pair = GearPairSpec(teeth=(20, 40), kind="spiral_bevel", outer_transverse_module=5e-3,
                        mean_spiral_angle=math.radians(35.0), shaft_angle=math.pi / 2,
                        face_width=30e-3)
    s = pair_summary(pair)
    cone = s.bevel
    d1 = math.atan(0.5)
    r_e = 0.05 * math.sqrt(5.0)
    r_m = r_e - 0.015
    assert cone.gears[0].pitch_angle == pytest.approx(d1, rel=1e-12)
    assert cone.gears[1].pitch_angle == pytest.approx(math.pi / 2 - d1, rel=1e-12)
    assert cone.outer_cone_distance == pytest.approx(r_e, rel=1e-12)
    assert cone.mean_cone_distance == pytest.approx(r_m, rel=1e-12)
    m_mn = 5e-3 * r_m / r_e * math.cos(math.radians(35.0))
    assert s.normal_module == pytest.approx(m_mn, rel=1e-12)
    for i, (z, delta) in enumerate(((20, d1), (40, math.pi / 2 - d1))):
        gear = cone.gears[i]
        assert gear.outer_pitch_diameter == pytest.approx(z * 5e-3, rel=1e-12)
        assert gear.mean_pitch_diameter == pytest.approx(z * 5e-3 * r_m / r_e, rel=1e-12)
        assert gear.virtual_teeth == pytest.approx(z / math.cos(delta), rel=1e-12)
        assert gear.apex_to_mean_point == pytest.approx(r_m * math.cos(delta), rel=1e-12)
        assert gear.mean_tip_diameter == pytest.approx(
            gear.mean_pitch_diameter + 2 * m_mn * math.cos(delta), rel=1e-12)
    assert cone.gears[0].virtual_teeth == pytest.approx(22.3607, abs=5e-5)
    assert s.gears[0].teeth == 20 and s.kind == "spiral_bevel"


def test_bevel_contact_ratios_equal_iso_10300_closed_forms():
    """Second method: the virtual pair's ε_vα, ε_vβ and a_v solved as a cylindrical pair (what
    the model runs) equal the ISO 10300-1 closed forms of pipeline.gears.bevel (1e-10)."""
    pair = GearPairSpec(teeth=(23, 71), kind="spiral_bevel", outer_transverse_module=5e-3,
                        mean_spiral_angle=math.radians(30.0), shaft_angle=math.pi / 2,
                        face_width=38e-3)
    s = pair_summary(pair)
    virt = virtual_cylindrical_pair(pair)
    assert s.transverse_contact_ratio == pytest.approx(virt.transverse_contact_ratio, rel=1e-10)
    assert s.overlap_ratio == pytest.approx(virt.overlap_ratio, rel=1e-10)
    assert s.centre_distance == pytest.approx(virt.virtual_centre_distance, rel=1e-10)
    np.testing.assert_allclose([g.tip_diameter for g in s.gears], virt.tip_diameters,
                               rtol=1e-10)
    np.testing.assert_allclose([g.base_diameter for g in s.gears], virt.base_diameters,
                               rtol=1e-10)


@pytest.fixture(scope="module")
def default_pairs():
    """(case, mesh) → typed ste inputs of every mesh of the default study at 955 N·m."""
    study = prepare_study(load_yaml(DEFAULT_CONFIG_PATH), DEFAULT_CONFIG_PATH.parent)
    out = {}
    for name in ("optimal", "designed"):
        case = study.case(name)
        for mesh in case.meshes:
            out[name, mesh] = ste_inputs(ste_slice(case, mesh, "955"))
    return out


def test_default_study_contact_ratio_is_the_models(default_pairs):
    """Second method: for every mesh of the default study the summary's ε_α, ε_β and a_w are
    those the analytic STE model reports in its own info (loaded_ste on two positions), equal
    to round-off (1e-12)."""
    for key, inputs in default_pairs.items():
        s = pair_summary(inputs.gear_pair, inputs.gear_names)
        res = loaded_ste(inputs.gear_pair, [100.0], [0.0, 0.01])
        assert s.transverse_contact_ratio == pytest.approx(
            res.info["transverse_contact_ratio"], rel=1e-12), key
        assert s.overlap_ratio == pytest.approx(res.info["overlap_ratio"], rel=1e-12, abs=0)
        assert s.centre_distance == pytest.approx(res.info["centre_distance"], rel=1e-12)
        assert s.gears[0].base_diameter == pytest.approx(
            2 * res.info["base_radius_pinion"], rel=1e-12)
        if inputs.gear_pair.kind != "spiral_bevel":
            geom = cylindrical_pair_geometry(inputs.gear_pair)
            assert s.centre_distance == geom.tight_centre_distance


def test_round_trip_and_text_table(default_pairs):
    """Invariant: the summary read back from its variables is the same summary (exact); the
    text table names both gears and the centre distance in mm."""
    for inputs in default_pairs.values():
        s = pair_summary(inputs.gear_pair, inputs.gear_names)
        values = {k: v for k, (v, _) in summary_variables(s).items()}
        assert summary_from_variables(s.kind, inputs.gear_names, values) == s
        text = format_summary(s, "t")
        assert all(name in text for name in inputs.gear_names)
        assert f"{s.centre_distance * 1e3:.3f}" in text
    spur = pair_summary(default_pairs["optimal", "spur"].gear_pair)
    assert spur.centre_distance == pytest.approx(0.168, rel=1e-12)  # (31 + 65) 3.5 mm / 2
