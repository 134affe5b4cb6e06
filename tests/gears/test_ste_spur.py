"""Loaded STE of spur pairs: closed-form load-sharing identities, Harris map, errors."""

import numpy as np
import pytest

from pipeline.gears.analytic import angle_span, default_angles, loaded_ste
from pipeline.gears.compliance import tooth_compliance
from pipeline.gears.contact import linear_contact_stiffness
from pipeline.gears.errors import ModificationError
from pipeline.gears.mesh_geometry import cylindrical_pair_geometry
from pipeline.gears.modifications import cumulative_pitch_deviation
from pipeline.gears.spec import MicroGeometry, STEOptions

from .conftest import spur_case_b

LINEAR = STEOptions(contact_model="linear")


def _pair_stiffness(spec, geom, roll):
    """Tooth-pair stiffness [N/m] evaluated directly from the compliance functions."""
    b = spec.face_width
    c1 = tooth_compliance(geom.pinion, roll, spec.materials[0], spec.bore_diameter[0] / 2)
    c2 = tooth_compliance(geom.wheel, geom.line_of_action_length - roll, spec.materials[1],
                          spec.bore_diameter[1] / 2)
    return 1.0 / ((c1.total + c2.total) / b + 1.0 / linear_contact_stiffness(b, *spec.materials))


def test_unmodified_peak_to_peak_closed_form(case_b):
    """Closed form: an unmodified pair with load-independent pair stiffness has
    STE = F/Σk_j, so p-p = F (1/k_single − 1/k_double) with k_single the minimum of the pair
    stiffness over single contact and k_double the maximum of k(ξ) + k(ξ ± p_b) over double
    contact (docs/validation.md §6). Pair stiffness evaluated directly (2000 points) vs the
    solver (41-node interpolation, 2048 angles); tolerance 2e-3 relative."""
    g = cylindrical_pair_geometry(case_b)
    torque = 20.0
    force = torque / g.pinion.base_radius
    res = loaded_ste(case_b, [torque], default_angles(case_b, 2048), LINEAR)
    xi_b, xi_d = g.single_contact_limits()
    single = np.linspace(xi_d, xi_b, 2000)
    low = np.linspace(g.roll_start, xi_b, 2000)  # double contact: ξ_A ≤ ξ ≤ ξ_B
    k_single = _pair_stiffness(case_b, g, single).min()
    k_double = (_pair_stiffness(case_b, g, low) + _pair_stiffness(case_b, g, low + g.base_pitch))
    expect = force * (1 / k_single - 1 / k_double.max())
    assert res.peak_to_peak[0] == pytest.approx(expect, rel=2e-3)
    # loads: non-negative, sum to F; two pairs over a fraction ε_α − 1 of the cycle
    np.testing.assert_allclose(res.pair_load.sum(axis=-1), force, rtol=1e-9)
    assert res.pair_load.min() >= 0
    two = (res.in_contact[0].sum(axis=1) == 2).mean()
    assert two == pytest.approx(g.transverse_contact_ratio - 1, abs=2 / 2048)


def test_linear_law_is_linear_and_weber_law_stiffens(case_b):
    """Closed form: with a linear contact law STE/T is constant (1e-9); with the Weber law
    the STE grows slower than T (contact stiffens with load), the source paper's 'not linear
    with load'."""
    angles = default_angles(case_b, 64)
    lin = loaded_ste(case_b, [5.0, 20.0, 80.0], angles, LINEAR)
    ratio = lin.ste / lin.torques[:, None]
    np.testing.assert_allclose(ratio, np.broadcast_to(ratio[0], ratio.shape), rtol=1e-9)
    web = loaded_ste(case_b, [5.0, 20.0, 80.0], angles)
    per_torque = web.ste.mean(axis=1) / web.torques
    assert per_torque[0] > per_torque[1] > per_torque[2]
    assert np.all(web.ste > 0)


def test_harris_map_minimum_at_design_load():
    """Published behaviour (Harris 1958; docs/validation.md §6): short linear tip relief on both
    gears with extent (ε_α − 1)p_b and depth equal to the single-pair deflection at the design
    torque T_d gives a peak-to-peak STE versus torque with its minimum at T_d (grid ±25 %),
    there below 20 % of the unmodified value."""
    base = spur_case_b()
    g = cylindrical_pair_geometry(base)
    t_d = 10.0
    torques = np.array([2.5, 5.0, 7.5, 10.0, 12.5, 15.0, 20.0, 30.0])
    angles = default_angles(base, 128)
    ref = loaded_ste(base, torques, angles)
    i_d = int(np.argmin(np.abs(torques - t_d)))
    single = ref.in_contact[i_d].sum(axis=1) == 1
    c_a = ref.ste[i_d][single].max()
    relief = MicroGeometry(tip_relief=c_a,
                           tip_relief_length=(g.transverse_contact_ratio - 1) * g.base_pitch)
    mod = loaded_ste(spur_case_b(micro=(relief, relief)), torques, angles)
    i_min = int(np.argmin(mod.peak_to_peak))
    assert 0.75 * t_d <= torques[i_min] <= 1.25 * t_d
    assert mod.peak_to_peak[i_min] < 0.2 * ref.peak_to_peak[i_min]
    # at light load only the unrelieved part carries load: p-p grows towards C_a
    assert mod.peak_to_peak[0] > ref.peak_to_peak[0]
    # no-load TE (closed form): zero in single contact; in double contact both pairs are
    # relieved, e = C_a t and C_a (1 − t), so its maximum is C_a/2 (128 angles: 2 %)
    assert mod.unloaded_ste.min() == pytest.approx(0.0, abs=1e-15)
    assert mod.unloaded_ste.max() == pytest.approx(0.5 * c_a, rel=0.02)


def test_runout_adds_closed_form_term():
    """Closed form: a pinion eccentricity adds e_r sin(θ + φ) to every pair's separation, so
    STE = STE_perfect + e_r sin(θ + φ) at every angle (1e-12 m); the span is one revolution."""
    e_r, phi = 4e-6, 0.3
    mic = MicroGeometry(runout=e_r, runout_phase=phi)
    spec = spur_case_b(micro=(mic, MicroGeometry()))
    assert angle_span(spec) == pytest.approx(2 * np.pi)
    angles = default_angles(spec, 16)
    assert angles.size == 16 * 16
    res = loaded_ste(spec, [10.0, 20.0], angles)
    ref = loaded_ste(spur_case_b(), [10.0, 20.0], angles)
    np.testing.assert_allclose(res.ste - ref.ste,
                               np.broadcast_to(e_r * np.sin(angles + phi), ref.ste.shape),
                               atol=1e-12)


def test_single_pitch_error_in_single_contact():
    """Closed form: while one tooth pair k carries the load alone, δ = e_k + F/k_k, so a pitch
    deviation shifts the STE by −F_p,k (F_p the cumulative deviation, positive = flank advanced)
    there; the STE over a revolution differs tooth by tooth (1e-12 m)."""
    f_pt = np.zeros(16)
    f_pt[3] = 5e-6
    spec = spur_case_b(micro=(MicroGeometry(pitch_errors=tuple(f_pt)), MicroGeometry()))
    angles = default_angles(spec, 32)
    res = loaded_ste(spec, [20.0], angles)
    ref = loaded_ste(spur_case_b(), [20.0], angles)
    fp = cumulative_pitch_deviation(f_pt)
    single = res.in_contact[0].sum(axis=1) == 1
    single &= ref.in_contact[0].sum(axis=1) == 1
    k_loaded = np.array([res.pair_index[i][res.in_contact[0, i]][0] for i in range(angles.size)])
    expect = ref.ste[0] - fp[np.mod(k_loaded, 16)]
    np.testing.assert_allclose(res.ste[0][single], expect[single], atol=1e-12)
    assert np.ptp(res.ste[0]) > np.ptp(ref.ste[0]) + 1e-6


def test_modifications_larger_than_the_tooth_raise():
    """Bad input: a relief longer than the flank, a relief starting below the base circle, an
    amount larger than the tooth (e.g. µm typed as metres) and a non-positive torque."""
    spec = spur_case_b(micro=(MicroGeometry(tip_relief=5e-6, tip_relief_length=0.02),
                              MicroGeometry()))
    with pytest.raises(ModificationError, match="longer than the tooth flank"):
        loaded_ste(spec, [10.0], [0.0])
    spec = spur_case_b(micro=(MicroGeometry(tip_relief=5e-6, tip_relief_start_diameter=0.04),
                              MicroGeometry()))
    with pytest.raises(ModificationError, match="below the base diameter"):
        loaded_ste(spec, [10.0], [0.0])
    spec = spur_case_b(micro=(MicroGeometry(profile_crowning=20.0), MicroGeometry()))
    with pytest.raises(ModificationError, match="larger than the tooth"):
        loaded_ste(spec, [10.0], [0.0])
    with pytest.raises(ModificationError, match="exactly one"):
        loaded_ste(spur_case_b(micro=(MicroGeometry(tip_relief=1e-6), MicroGeometry())),
                   [10.0], [0.0])
    with pytest.raises(ValueError, match="torques"):
        loaded_ste(spur_case_b(), [-1.0], [0.0])
    with pytest.raises(ValueError, match="pitch_errors"):
        spur_case_b(micro=(MicroGeometry(pitch_errors=(1e-6,) * 5), MicroGeometry()))


def test_finite_difference_stiffness_equals_sum_of_pair_stiffnesses():
    """Closed form (docs/excitation.md §2, docs/validation.md §6): with load-independent pair
    stiffness the tangent stiffness ∂F/∂δ (central differences at T ± 1 %, as the stiffness stage
    does) equals Σ k_j over the loaded pairs wherever no pair changes contact state; with tip relief
    above the design load it equals the unmodified mesh stiffness F/δ (1e-6)."""
    base = spur_case_b()
    g = cylindrical_pair_geometry(base)
    relief = MicroGeometry(tip_relief=3e-6,
                           tip_relief_length=(g.transverse_contact_ratio - 1) * g.base_pitch)
    spec = spur_case_b(micro=(relief, relief))
    angles = default_angles(spec, 256)
    t = np.array([19.8, 20.0, 20.2])
    res = loaded_ste(spec, t, angles, LINEAR)
    ref = loaded_ste(base, [20.0], angles, LINEAR)
    rb1 = g.pinion.base_radius
    k_fd = (t[2] - t[0]) / rb1 / (res.ste[2] - res.ste[0])
    k_sum = (20.0 / rb1) / ref.ste[0]
    same = np.all(res.in_contact == ref.in_contact[0][None], axis=(0, 2))
    assert same.mean() > 0.9
    np.testing.assert_allclose(k_fd[same], k_sum[same], rtol=1e-6)


def test_backlash_and_profile_shift_geometry():
    """Closed form: a centre distance above the tight-mesh value changes α_wt to
    arccos((r_b1 + r_b2)/a_w) and shortens the path of contact; STE remains positive and the
    loads sum to T/r_b1 (1e-9)."""
    spec = spur_case_b(profile_shift=(0.3, -0.1))
    g0 = cylindrical_pair_geometry(spec)
    wide = spur_case_b(profile_shift=(0.3, -0.1), centre_distance=g0.centre_distance + 0.1e-3)
    g1 = cylindrical_pair_geometry(wide)
    assert g1.working_pressure_angle == pytest.approx(
        np.arccos((g0.pinion.base_radius + g0.wheel.base_radius) / (g0.centre_distance + 1e-4)),
        rel=1e-12)
    assert g1.path_of_contact < g0.path_of_contact
    res = loaded_ste(wide, [15.0], default_angles(wide, 64))
    np.testing.assert_allclose(res.pair_load.sum(axis=-1), 15.0 / g1.pinion.base_radius,
                               rtol=1e-9)
    assert np.all(res.ste > 0)


def test_solid_body_default_bore():
    """Documented default (compliance module): a solid body (bore 0) is treated as clamped at
    r_int = r_f/2, so it equals bore diameters (r_f1, r_f2) exactly (1e-12)."""
    solid = spur_case_b(bore_diameter=(0.0, 0.0))
    g = cylindrical_pair_geometry(solid)
    explicit = spur_case_b(bore_diameter=(g.pinion.root_radius, g.wheel.root_radius))
    angles = default_angles(solid, 32)
    a = loaded_ste(solid, [20.0], angles)
    b = loaded_ste(explicit, [20.0], angles)
    np.testing.assert_allclose(a.ste, b.ste, rtol=1e-12)
