"""Spur tooth-pair stiffness against ROSS GearElementTVMS, term by term.

Reference kind: code-to-code [C]. The ROSS numbers below are ROSS 2.3.0 (``ross-rotordynamics``
on PyPI, petrobras/ross) ``GearElementTVMS``/``Mesh``, run by ``benchmarks/bench_tvms_ross.py``
on 2026-12-17 (its "ROSS values" block, 5 significant digits; reproduce with
``/tmp/ross-venv/bin/python benchmarks/bench_tvms_ross.py`` after the venv set-up of its
docstring). This test does not import ross.

Same inputs in both codes: spur, α_n = 20°, h_aP* = 1, h_fP* = 1.25, ρ_fP* = 0.25/(1 − sin 20°)
(ROSS's tip radius), E = 206.8 GPa, ν = 0.3, bores of docs/validation.md §5 (16/48: r_int =
9.76 mm, others r_int = r_f/2). The two codes share the beam model (Yang–Lin/Ma et al. 2014
potential energy on the trochoid + involute), the Sainsot (2004) coefficient table and the
constant Hertz law k_h = πEb/(4(1 − ν²)); they differ in

* beam terms: plane strain E/(1 − ν²) here, plane stress E in ROSS (bending and axial × (1 − ν²)
  here; shear uses G in both) — checked to 2e-4 (5-digit rounding of the recorded values);
* foundation: (i) ROSS's θ_f formula uses h_a* where the root point of its own trochoid needs
  h_fP* = h_a* + c*, so its θ_f is 2c* tan α_n / z smaller (2e-4); (ii) ROSS's u = Y_c − r_f
  drops the −X_c tan α₁ of the load-line/centre-line crossing; (iii) ROSS does not clip
  h_f = r_f/r_int to the fitted range [1.4, 7] (only the 48-tooth wheel of 16/48, h_f = 7.4).
  With ROSS's three conventions the project's Sainsot formula gives ROSS's value (2e-4).

At the pitch point these make the project's pair compliance 10.4–10.9 % smaller than ROSS's
(foundation 9.7–10.5 % of ROSS's total, plane strain 0.45–0.7 %), the pair 11.6–12.3 %
stiffer; along the path the foundation share changes, and the benchmark finds the single-pair,
double-pair and mean ratios 0.8–1.0 % below the pitch-point ratio, hence the ±1.5 % band of
the last test (pipeline/gears/README.md has the table).
"""

import numpy as np
import pytest

from pipeline.gears.analytic import default_angles, loaded_ste
from pipeline.gears.compliance import contact_point, sainsot_coefficient, tooth_compliance
from pipeline.gears.contact import linear_contact_stiffness
from pipeline.gears.mesh_geometry import cylindrical_pair_geometry
from pipeline.gears.spec import GearPairSpec, Material, STEOptions

E, NU = 206.8e9, 0.3
ALPHA_N = float(np.radians(20.0))
RHO = 0.25 / (1 - np.sin(ALPHA_N))
TERMS = ("bending", "shear", "axial", "foundation")
# z1, z2, m [m], b [m], bore radius [m] (None: r_f/2)
PAIRS = {
    "19/48": (19, 48, 3.2e-3, 16e-3, None),
    "20/40": (20, 40, 3.0e-3, 23e-3, None),
    "16/48": (16, 48, 3.175e-3, 16e-3, 9.76e-3),
    "28/28": (28, 28, 3.175e-3, 6.35e-3, None),
}
# ROSS 2.3.0, benchmarks/bench_tvms_ross.py, 2026-12-17. pitch: compliance terms [m/N] of one
# tooth of width b at the pitch point (GearElementTVMS._inv_kb/_inv_ks/_inv_ka/_inv_kf) and
# tooth_dict["root_angle"] [rad]; kh: Mesh.hertzian_stiffness [N/m]; path: ROSS's tooth model
# on the exact path of contact, single-/double-contact extremes and period mean [N/m].
_G19 = {"bending": 2.0817e-10, "shear": 6.4772e-10, "axial": 1.5459e-11,
        "foundation": 1.3922e-09, "theta_f": 0.14899}
_W48 = {"bending": 1.1791e-10, "shear": 5.6751e-10, "axial": 1.9489e-11,
        "foundation": 1.4015e-09, "theta_f": 0.058976}
_G28 = {"bending": 3.883e-10, "shear": 1.5217e-09, "axial": 4.4379e-11,
        "foundation": 3.4559e-09, "theta_f": 0.1011}
ROSS = {
    "19/48": {"pitch": {"pinion": _G19, "wheel": _W48}, "kh": 2.8557e09,
              "path": {"single_min": 2.0822e8, "single_max": 2.1198e8, "double_min": 3.5722e8,
                       "double_max": 3.7385e8, "mean": 3.1329e8}},
    "20/40": {"pitch": {"pinion": {"bending": 1.3824e-10, "shear": 4.4572e-10,
                                   "axial": 1.0987e-11, "foundation": 9.649e-10,
                                   "theta_f": 0.14154},
                        "wheel": {"bending": 8.8429e-11, "shear": 4.0176e-10,
                                  "axial": 1.3194e-11, "foundation": 9.6313e-10,
                                  "theta_f": 0.070771}},
              "kh": 4.1051e09,
              "path": {"single_min": 3.0053e8, "single_max": 3.0592e8, "double_min": 5.1520e8,
                       "double_max": 5.3882e8, "mean": 4.4982e8}},
    "16/48": {"pitch": {"pinion": {"bending": 2.4755e-10, "shear": 6.7457e-10,
                                   "axial": 1.4202e-11, "foundation": 1.4826e-09,
                                   "theta_f": 0.17693},
                        "wheel": {**_W48, "foundation": 4.614e-09}},
              "kh": 2.8557e09,
              "path": {"single_min": 1.2250e8, "single_max": 1.2379e8, "double_min": 2.2090e8,
                       "double_max": 2.2885e8, "mean": 1.8775e8}},
    "28/28": {"pitch": {"pinion": _G28, "wheel": _G28}, "kh": 1.1334e09,
              "path": {"single_min": 0.84121e8, "single_max": 0.85448e8,
                       "double_min": 1.4427e8, "double_max": 1.5069e8, "mean": 1.2576e8}},
}
RTOL_SAME = 2e-4  # same model: 5-digit rounding of the ROSS values (quadrature ≤ 6e-6)
BAND = 0.015  # path ratios vs the pitch-point ratio, see module docstring


def _spec(name):
    z1, z2, m, b, r_int = PAIRS[name]
    mat = Material(youngs_modulus=E, poisson_ratio=NU)
    base = dict(teeth=(z1, z2), normal_module=m, face_width=b, materials=(mat, mat),
                tip_radius_coefficient=(RHO, RHO))
    if r_int is None:
        g = cylindrical_pair_geometry(GearPairSpec(**base))
        bores = (g.pinion.root_radius, g.wheel.root_radius)
    else:
        bores = (2 * r_int, 2 * r_int)
    return GearPairSpec(**base, bore_diameter=bores)


def _pitch_terms(name):
    """[(gear, profile, roll, bore radius, project compliances [m/N])] at the pitch point."""
    spec = _spec(name)
    g = cylindrical_pair_geometry(spec)
    out = []
    for i, (key, prof) in enumerate((("pinion", g.pinion), ("wheel", g.wheel))):
        roll = g.roll_pitch if i == 0 else g.line_of_action_length - g.roll_pitch
        r_int = 0.5 * spec.bore_diameter[i]
        c = tooth_compliance(prof, roll, spec.materials[i], r_int)
        out.append((key, prof, roll, r_int,
                    {t: float(getattr(c, t)[0]) / spec.face_width for t in TERMS}))
    return spec, out


@pytest.mark.parametrize("name", sorted(PAIRS))
def test_beam_terms_equal_ross_in_plane_stress(name):
    """[C] ROSS 2.3.0 (module docstring): bending, shear and axial compliances at the pitch
    point equal ROSS's once the plane-strain modulus is taken back to plane stress (bending
    and axial × 1/(1 − ν²), shear unchanged), within 2e-4 on both gears."""
    _, gears = _pitch_terms(name)
    for key, _, _, _, ours in gears:
        ref = ROSS[name]["pitch"][key]
        assert ours["bending"] / (1 - NU**2) == pytest.approx(ref["bending"], rel=RTOL_SAME)
        assert ours["axial"] / (1 - NU**2) == pytest.approx(ref["axial"], rel=RTOL_SAME)
        assert ours["shear"] == pytest.approx(ref["shear"], rel=RTOL_SAME)


@pytest.mark.parametrize("name", sorted(PAIRS))
def test_foundation_equals_ross_with_ross_conventions(name):
    """[C] ROSS 2.3.0: the project's Sainsot formula with ROSS's θ_f, u = Y_c − r_f and an
    unclipped h_f reproduces ROSS's foundation compliance (2e-4); ROSS's θ_f is the profile's
    root half angle less 2c* tan α_n / z (its closed formula has h_a* for h_fP*), 2e-4. The
    project's own value is smaller (0.83–0.87 of ROSS) by exactly these conventions."""
    spec, gears = _pitch_terms(name)
    for i, (key, prof, roll, r_int, ours) in enumerate(gears):
        ref = ROSS[name]["pitch"][key]
        z = spec.teeth[i]
        assert ref["theta_f"] == pytest.approx(
            prof.root_half_angle - 2 * 0.25 * np.tan(ALPHA_N) / z, rel=RTOL_SAME)
        x_c, y_c, a1 = (float(v) for v in contact_point(prof, roll))
        h_f, th = prof.root_radius / r_int, ref["theta_f"]
        k = {n: sainsot_coefficient(n, h_f, th) for n in "LMPQ"}
        lam = (y_c - prof.root_radius) / (2 * prof.root_radius * th)
        c_f = np.cos(a1) ** 2 / (E * spec.face_width) * (
            k["L"] * lam**2 + k["M"] * lam + k["P"] * (1 + k["Q"] * np.tan(a1) ** 2))
        assert c_f == pytest.approx(ref["foundation"], rel=RTOL_SAME)
        assert 0.82 < ours["foundation"] / ref["foundation"] < 0.88


@pytest.mark.parametrize("name", sorted(PAIRS))
def test_mesh_stiffness_within_explained_band_of_ross(name):
    """[C] ROSS 2.3.0: same Hertz k_h (1e-4); with ROSS's contact law (linear) the project's
    single-pair min/max, double-pair min/max and mean stiffness over one mesh period (loaded_ste,
    10 N·m) are ROSS's times the pitch-point compliance ratio ROSS/ours built from the recorded
    terms, within ±1.5 % (module docstring)."""
    spec, gears = _pitch_terms(name)
    ref = ROSS[name]
    assert linear_contact_stiffness(spec.face_width, *spec.materials) == pytest.approx(
        ref["kh"], rel=1e-4)
    c_ross = 1 / ref["kh"] + sum(ref["pitch"][k][t] for k in ("pinion", "wheel") for t in TERMS)
    c_ours = 1 / ref["kh"] + sum(sum(g[-1].values()) for g in gears)
    ratio = c_ross / c_ours
    assert 1.11 < ratio < 1.13
    res = loaded_ste(spec, [10.0], default_angles(spec, 256), STEOptions(contact_model="linear"))
    k = (10.0 / res.reference_radius) / res.ste[0]
    n = res.in_contact[0].sum(axis=1)
    ours = {"single_min": k[n == 1].min(), "single_max": k[n == 1].max(),
            "double_min": k[n == 2].min(), "double_max": k[n == 2].max(), "mean": k.mean()}
    for key, v in ours.items():
        assert v / (ref["path"][key] * ratio) == pytest.approx(1.0, abs=BAND), key
