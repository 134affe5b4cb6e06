"""Code-to-code benchmark: spur mesh stiffness of ``pipeline.gears`` against ROSS.

Independent implementation: ROSS 2.3.0 (``ross-rotordynamics`` on PyPI, petrobras/ross),
class ``GearElementTVMS`` — potential-energy tooth (bending, shear 1.2, axial compression on
the trochoid + involute, plane stress E), Sainsot et al. (2004) fillet foundation, constant
Hertz k_h = πEb/(4(1 − ν²)). ROSS is never a dependency of the project or of its tests: it
lives in its own virtual environment, used by this script only:

    python -m venv /tmp/ross-venv
    /tmp/ross-venv/bin/pip install ross-rotordynamics==2.3.0 "plotly<6"
    /tmp/ross-venv/bin/python benchmarks/bench_tvms_ross.py

(``import ross`` 2.3.0 fails with plotly ≥ 6, which dropped the ``scattermapbox`` trace its
theme sets, hence the pin.) The script puts this checkout on ``sys.path``, so the project is
run from source with the venv's numpy/scipy. Without ross (e.g. ``run_all.py``) it prints the
project's side only.

Pairs (docs/validation.md §5 cases B–E), E = 206.8 GPa, ν = 0.3 on both gears, α_n = 20°, ISO 53
rack h_aP* = 1, h_fP* = 1.25, ρ_fP* = 0.25/(1 − sin 20°) (ROSS's tip radius; the project's
default 0.38 changes the stiffness by < 1e-4), bores as in tests/gears/test_stiffness_references.py
(case B: r_int = 9.76 mm; others r_int = r_f/2, h_f = 2), 10 N·m on the pinion.

Printed, per pair:

1. term by term, the compliance of one tooth pair at the pitch point [µm/kN] per gear —
   bending, shear, axial, foundation — and the contact, for ROSS and for the project, with
   the project's beam terms converted to plane stress (× 1/(1 − ν²)) and the foundation
   re-evaluated step by step with ROSS's three conventions (θ_f, u_f, h_f clipping);
2. single-pair stiffness min/max over the single-contact zone [ξ_B, ξ_D], double-contact
   min/max and the mean over one mesh period [N/m]: ROSS's tooth model on the exact path of
   contact (the same contact points as the project), ROSS's own ``Mesh`` kinematics, and the
   project's ``loaded_ste`` with the linear (ROSS's) and the Weber contact law.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pipeline.gears.analytic import default_angles, loaded_ste  # noqa: E402
from pipeline.gears.compliance import (  # noqa: E402
    HF_RANGE,
    contact_point,
    sainsot_coefficient,
    tooth_compliance,
)
from pipeline.gears.contact import linear_contact_stiffness, weber_approach  # noqa: E402
from pipeline.gears.mesh_geometry import cylindrical_pair_geometry  # noqa: E402
from pipeline.gears.spec import GearPairSpec, Material, STEOptions  # noqa: E402

E, NU = 206.8e9, 0.3
ALPHA_N = float(np.radians(20.0))
RHO_ROSS = 0.25 / (1 - np.sin(ALPHA_N))  # ROSS: r_ρ = c* m/(1 − sin α)
TORQUE = 10.0
# name: z1, z2, m [m], b [m], bore radius [m] (None: r_f/2 of each gear)
CASES = {
    "19/48": (19, 48, 3.2e-3, 16e-3, None),
    "20/40": (20, 40, 3.0e-3, 23e-3, None),
    "16/48": (16, 48, 3.175e-3, 16e-3, 9.76e-3),
    "28/28": (28, 28, 3.175e-3, 6.35e-3, None),
}
TERMS = ("bending", "shear", "axial", "foundation")


def project_spec(name: str, tip_radius_coefficient: float = RHO_ROSS) -> GearPairSpec:
    """The pair ``name`` of :data:`CASES` as a project spec (bores resolved)."""
    z1, z2, m, b, r_int = CASES[name]
    mat = Material(youngs_modulus=E, poisson_ratio=NU)
    base = dict(teeth=(z1, z2), normal_module=m, face_width=b, materials=(mat, mat),
                tip_radius_coefficient=(tip_radius_coefficient,) * 2)
    if r_int is None:
        g = cylindrical_pair_geometry(GearPairSpec(**base))
        bores = (g.pinion.root_radius, g.wheel.root_radius)  # diameter = r_f → r_int = r_f/2
    else:
        bores = (2 * r_int, 2 * r_int)
    return GearPairSpec(**base, bore_diameter=bores)


def project_terms(spec: GearPairSpec, roll_1: float) -> dict:
    """Per-gear compliance terms [m/N] of one tooth pair at pinion roll ξ₁ [m] (÷ b)."""
    g = cylindrical_pair_geometry(spec)
    b = spec.face_width
    out = {}
    for key, prof, roll, mat, d in (("pinion", g.pinion, roll_1, spec.materials[0],
                                     spec.bore_diameter[0]),
                                    ("wheel", g.wheel, g.line_of_action_length - roll_1,
                                     spec.materials[1], spec.bore_diameter[1])):
        c = tooth_compliance(prof, roll, mat, 0.5 * d)
        out[key] = {t: float(getattr(c, t)[0]) / b for t in TERMS}
    out["contact_linear"] = 1.0 / linear_contact_stiffness(b, *spec.materials)
    force = TORQUE / g.pinion.base_radius
    h = []
    for prof, roll in ((g.pinion, roll_1), (g.wheel, g.line_of_action_length - roll_1)):
        x_c, _, a1 = contact_point(prof, roll)
        h.append(float(x_c / np.cos(a1)))
    out["contact_weber"] = float(weber_approach(
        force, b, roll_1, g.line_of_action_length - roll_1, *h, *spec.materials)) / force
    return out


def foundation_steps(prof, roll: float, bore_radius: float, theta_f_ross: float, b: float):
    """Foundation compliance [m/N] with ROSS's conventions switched to the project's one by one.

    ROSS: θ_f from its closed formula, u = Y_c − r_f, h_f = r_f/r_int unclipped. Steps:
    (ROSS) → θ_f of the generated profile → u_f to the load line/centre line crossing
    (− X_c tan α₁) → h_f clipped to the Sainsot fit range (= project).
    """
    x_c, y_c, a1 = (float(v) for v in contact_point(prof, roll))
    r_f = prof.root_radius
    h_raw = r_f / bore_radius

    def cf(theta_f, u, h):
        lam = u / (2 * r_f * theta_f)
        k = {n: sainsot_coefficient(n, h, theta_f) for n in "LMPQ"}
        return np.cos(a1) ** 2 / (E * b) * (
            k["L"] * lam**2 + k["M"] * lam + k["P"] * (1 + k["Q"] * np.tan(a1) ** 2))

    th = prof.root_half_angle
    u_ross, u_ours = y_c - r_f, y_c - x_c * np.tan(a1) - r_f
    return {"ROSS conventions": cf(theta_f_ross, u_ross, h_raw),
            "+ theta_f of profile": cf(th, u_ross, h_raw),
            "+ u_f - X tan(a1)": cf(th, u_ours, h_raw),
            "+ h_f clipped": cf(th, u_ours, float(np.clip(h_raw, *HF_RANGE)))}


def project_curve(spec: GearPairSpec, model: str) -> dict:
    """Single/double-pair stiffness and mean [N/m] from ``loaded_ste`` at :data:`TORQUE`."""
    res = loaded_ste(spec, [TORQUE], default_angles(spec, 256), STEOptions(contact_model=model))
    k = (TORQUE / res.reference_radius) / res.ste[0]
    n_pairs = res.in_contact[0].sum(axis=1)
    return _stats(k, n_pairs)


def _stats(k, n_pairs) -> dict:
    k, n_pairs = np.asarray(k), np.asarray(n_pairs)
    s, d = k[n_pairs == 1], k[n_pairs == 2]
    return {"single_min": s.min(), "single_max": s.max(), "double_min": d.min(),
            "double_max": d.max(), "mean": k.mean()}


def path_rolls(spec: GearPairSpec, n: int = 120):
    """Pinion rolls of the pairs in contact at n uniform positions of one mesh period."""
    g = cylindrical_pair_geometry(spec)
    u = np.arange(n) * g.base_pitch / n
    return [[xi for xi in g.roll_start + u_i + g.base_pitch * np.arange(3)
             if xi <= g.roll_end * (1 + 1e-12)] for u_i in u]


# ------------------------------------------------------------------ ROSS side
def ross_pair(spec: GearPairSpec):
    """ROSS GearElementTVMS driving/driven gears and their Mesh for the same pair."""
    import ross
    from ross.gear_element import GearElementTVMS, Mesh

    mat = ross.Material(name="steel_bench", rho=7850.0, E=E, Poisson=NU)
    gears = [GearElementTVMS(n=2 * i, material=mat, width=spec.face_width,
                             bore_diameter=spec.bore_diameter[i], module=spec.normal_module,
                             n_teeth=spec.teeth[i], pr_angle=ALPHA_N) for i in (0, 1)]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mesh = Mesh(gears[0], gears[1])
    notes = sorted({str(w.message)[:60] for w in caught})
    return gears, mesh, notes


def ross_terms(gear, roll: float) -> dict:
    """ROSS compliance terms [m/N] of one tooth at its own roll length [m] (private API:
    ``_to_tau`` gives β = tan α − θ_b, ``_inv_k*`` the four potential-energy terms)."""
    beta = gear._to_tau(float(np.arctan(roll / gear.base_radius)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return {"bending": gear._inv_kb(beta), "shear": gear._inv_ks(beta),
                "axial": gear._inv_ka(beta), "foundation": gear._inv_kf(beta)}


def ross_pair_stiffness(gears, mesh, g, roll_1: float) -> float:
    """ROSS single-pair stiffness [N/m] at the exact contact point of pinion roll ξ₁."""
    c = (sum(ross_terms(gears[0], roll_1).values())
         + sum(ross_terms(gears[1], g.line_of_action_length - roll_1).values()))
    return 1.0 / (c + 1.0 / mesh.hertzian_stiffness)


def _fmt(x, scale=1e9):
    return f"{x * scale:8.4f}"


def main() -> None:
    try:
        import ross  # noqa: F401
        have_ross = True
    except Exception as exc:  # noqa: BLE001 — any import failure means: project side only
        print(f"ross not importable ({type(exc).__name__}); project side only. See docstring.")
        have_ross = False
    rows = []
    for name in CASES:
        spec = project_spec(name)
        g = cylindrical_pair_geometry(spec)
        xi_p = g.roll_pitch
        ours = project_terms(spec, xi_p)
        print(f"\n=== {name}  m={spec.normal_module * 1e3:g} mm  b={spec.face_width * 1e3:g} mm"
              f"  bores {spec.bore_diameter[0] * 1e3:.3f}/{spec.bore_diameter[1] * 1e3:.3f} mm"
              f"  eps_a={g.transverse_contact_ratio:.4f}")
        print("pitch-point compliance of one pair [um/kN]; 'ours PS' = ours x 1/(1-nu^2)")
        print(f"{'gear':7s}{'term':12s}{'ROSS':>9s}{'ours':>9s}{'ours PS':>9s}{'ours/ROSS':>10s}")
        if have_ross:
            gears, mesh, notes = ross_pair(spec)
        tot_r, tot_o = 0.0, 0.0
        for i, key in enumerate(("pinion", "wheel")):
            roll = xi_p if i == 0 else g.line_of_action_length - xi_p
            rt = ross_terms(gears[i], roll) if have_ross else dict.fromkeys(TERMS, np.nan)
            for t in TERMS:
                o = ours[key][t]
                ps = o / (1 - NU**2) if t in ("bending", "axial") else o
                tot_r += rt[t]
                tot_o += o
                print(f"{key:7s}{t:12s}{_fmt(rt[t])} {_fmt(o)} {_fmt(ps)}  {o / rt[t]:8.4f}")
            prof = (g.pinion, g.wheel)[i]
            th_r = gears[i].tooth_dict["root_angle"] if have_ross else np.nan
            steps = foundation_steps(prof, roll, 0.5 * spec.bore_diameter[i], th_r,
                                     spec.face_width)
            print(f"         foundation steps: theta_f ROSS {th_r:.5f} / profile "
                  f"{prof.root_half_angle:.5f} rad, h_f = "
                  f"{prof.root_radius / (0.5 * spec.bore_diameter[i]):.3f}")
            for label, v in steps.items():
                print(f"           {label:24s}{_fmt(v)}")
        kh_r = 1.0 / mesh.hertzian_stiffness if have_ross else np.nan
        print(f"{'pair':7s}{'contact lin':12s}{_fmt(kh_r)} {_fmt(ours['contact_linear'])}"
              f"{'':10s}{ours['contact_linear'] / kh_r:8.4f}")
        print(f"{'pair':7s}{'contact Web':12s}{'':9s} {_fmt(ours['contact_weber'])}")
        tot_r += kh_r
        tot_o += ours["contact_linear"]
        print(f"{'pair':7s}{'total lin':12s}{_fmt(tot_r)} {_fmt(tot_o)}{'':10s}"
              f"{tot_o / tot_r:8.4f}")
        row = {"name": name, "lin": project_curve(spec, "linear"),
               "web": project_curve(spec, "weber"),
               "lin_038": project_curve(project_spec(name, 0.38), "linear")}
        if have_ross:
            rolls = path_rolls(spec)
            k_pos = [sum(ross_pair_stiffness(gears, mesh, g, xi) for xi in r) for r in rolls]
            row["ross_path"] = _stats(k_pos, [len(r) for r in rolls])
            km = np.asarray(mesh.stiffness_range)
            row["ross_mesh"] = {"min": km.min(), "max": km.max(), "mean": km.mean(),
                                "eps": mesh.contact_ratio}
            row["notes"] = notes
            row["pitch"] = {key: {**ross_terms(gears[i], xi_p if i == 0
                                               else g.line_of_action_length - xi_p),
                                  "theta_f": float(gears[i].tooth_dict["root_angle"])}
                            for i, key in enumerate(("pinion", "wheel"))}
            row["kh"] = float(mesh.hertzian_stiffness)
        rows.append(row)
    print("\n=== mesh stiffness [1e8 N/m], 10 N·m")
    hdr = ["pair", "code", "single min", "single max", "double min", "double max", "mean"]
    print("".join(f"{h:>12s}" for h in hdr))
    for row in rows:
        entries = [("ROSS path", row.get("ross_path")), ("ours lin", row["lin"]),
                   ("ours Weber", row["web"])]
        for code, st in entries:
            if st is None:
                continue
            vals = [st[k] / 1e8 for k in ("single_min", "single_max", "double_min",
                                           "double_max", "mean")]
            print(f"{row['name']:>12s}{code:>12s}" + "".join(f"{v:12.4f}" for v in vals))
        if "ross_path" in row:
            rm, rp, lin = row["ross_mesh"], row["ross_path"], row["lin"]
            print(f"{row['name']:>12s}{'ROSS Mesh':>12s}{rm['min'] / 1e8:12.4f}"
                  f"{'(own kinematics: min/max/mean) ':>36s}{rm['max'] / 1e8:.4f} / "
                  f"{rm['mean'] / 1e8:.4f}, eps {rm['eps']:.4f}")
            print(f"{'':>12s}{'lin/ROSS':>12s}"
                  + "".join(f"{lin[k] / rp[k]:12.4f}" for k in ("single_min", "single_max",
                                                                "double_min", "double_max",
                                                                "mean")))
            if row["notes"]:
                print(f"{'':>24s}ROSS warnings: {row['notes']}")
        lin, l38 = row["lin"], row["lin_038"]
        print(f"{'':>12s}{'rho* 0.38':>12s}  mean changes by "
              f"{l38['mean'] / lin['mean'] - 1:+.2e} (project default tip radius)")
    if have_ross:
        print("\n=== ROSS values for tests/gears/test_tvms_ross.py (5 significant digits)")
        print("ROSS = {")
        for row in rows:
            pitch = {k: {t: float(f"{v:.5g}") for t, v in d.items()} for k, d in
                     row["pitch"].items()}
            path = {k: float(f"{v:.5g}") for k, v in row["ross_path"].items()}
            mesh = {k: float(f"{v:.5g}") for k, v in row["ross_mesh"].items()}
            print(f'    "{row["name"]}": {{"pitch": {pitch},\n        "kh": {row["kh"]:.5g}, '
                  f'"path": {path},\n        "mesh": {mesh}}},')
        print("}")


if __name__ == "__main__":
    main()
