"""Gear and mesh summary of one pair: the diameters, centre distance, contact ratios and cone
data an analyst places shafts with (SI: m, rad; the text table in mm and degrees).

Everything comes from the geometry the analytic tooth-contact model itself builds, so the
numbers are the model's, not a second calculation:

* cylindrical (spur, helical, external) pairs: :func:`pipeline.gears.mesh_geometry.
  cylindrical_pair_geometry` and its rack-generated :class:`pipeline.gears.profile.ToothProfile`
  (ISO 21771, ISO 53 basic rack):

      d = z m_n / cos β,  d_b = d cos α_t,  tan α_t = tan α_n / cos β,
      d_a = d + 2 (h_aP* + x) m_n,  d_f = d − 2 (h_fP* − x) m_n,
      inv α_wt = inv α_t + 2 tan α_n (x₁ + x₂)/(z₁ + z₂),  a_w = (d_b1 + d_b2) / (2 cos α_wt),
      ε_α = [√(d_a1² − d_b1²) + √(d_a2² − d_b2²) − 2 a_w sin α_wt] / (2 p_bt),
      p_bt = π m_n cos α_t / cos β,  ε_β = b sin|β| / (π m_n),  ε_γ = ε_α + ε_β

  (the tip diameter carries no tip shortening k m_n: the model's tooth has none). a_w is the
  tight-mesh (zero backlash) centre distance the configuration check demands of the shaft
  positions, or the spec's ``centre_distance`` when given.

* spiral bevel pairs: the pitch cone of ISO 23509 and the virtual cylindrical pair of
  ISO 10300-1 method B1 that the model solves (:func:`pipeline.gears.bevel.
  virtual_cylindrical_pair`):

      tan δ₁ = sin Σ / (z₂/z₁ + cos Σ),  δ₂ = Σ − δ₁,  d_e = z m_et,
      R_e = d_e1 / (2 sin δ₁),  R_m = R_e − b/2,  d_m = d_e R_m / R_e,
      m_mn = m_et (R_m / R_e) cos β_m,  z_v = z / cos δ,
      d_am = d_m + 2 h_am cos δ,  d_fm = d_m − 2 h_fm cos δ,  h_am = (h_aP* + x) m_mn,
      h_fm = (h_fP* − x) m_mn (at the mean point M; the heel's tip and root diameters depend
      on the depth taper, which the model does not have),

  the distance from the pitch apex to the foot of the mean point on each gear's axis,
  R_m cos δ (where the configuration check wants the gear node), and the virtual pair's
  diameters d_v = z_v m_mn / cos β_m, d_va, d_vf, d_vb, centre distance a_v = (d_v1 + d_v2)/2
  and contact ratios ε_vα, ε_vβ = b sin β_m / (π m_mn), as the cylindrical ones above on the
  virtual pair (they equal the closed forms of :mod:`pipeline.gears.bevel`).

Internal gears: :class:`pipeline.gears.spec.GearPairSpec` has external gears only, and so has
this summary.

Worked example (closed form; ``tests/gears/test_summary.py``): spur z = 20/40, m = 5 mm,
α = 20°, x = 0, h_aP* = 1, h_fP* = 1.25: d = 100 / 200 mm, d_a = 110 / 210 mm,
d_f = 87.5 / 187.5 mm, d_b = 93.969 / 187.939 mm, a = 150 mm, α_wt = 20°,
ε_α = (28.591 + 46.849 − 51.303) / 14.761 = 1.6352. Helical, the same with β = 15° and
b = 50 mm: ε_β = 50 sin 15° / (5π) = 0.82385. Bevel z = 20/40, Σ = 90°, m_et = 5 mm,
b = 30 mm: δ = 26.565° / 63.435°, R_e = 50 √5 = 111.803 mm, R_m = 96.803 mm,
z_v = 22.361 / 89.443.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .bevel import virtual_cylindrical_pair
from .mesh_geometry import cylindrical_pair_geometry
from .profile import ToothProfile
from .spec import GearPairSpec


@dataclass(frozen=True)
class GearSummary:
    """One gear of a pair (SI). For a bevel gear: its virtual cylindrical gear at the mean
    point (see :class:`BevelGearSummary` for the cone).

    Attributes
    ----------
    name : the gear's name (driver first)
    teeth : z [1] (the real bevel gear's, not the virtual one's)
    profile_shift : x [1]
    reference_diameter : d = z m_n / cos β [m] (bevel: d_v of the virtual gear)
    tip_diameter : d_a = d + 2 (h_aP* + x) m_n [m]
    root_diameter : d_f = d − 2 (h_fP* − x) m_n [m]
    base_diameter : d_b = d cos α_t [m]
    """

    name: str
    teeth: int
    profile_shift: float
    reference_diameter: float
    tip_diameter: float
    root_diameter: float
    base_diameter: float


@dataclass(frozen=True)
class BevelGearSummary:
    """The pitch cone of one bevel gear (ISO 23509; SI, rad).

    Attributes
    ----------
    pitch_angle : δ [rad]
    outer_pitch_diameter : d_e = z m_et [m]
    mean_pitch_diameter : d_m = d_e R_m / R_e [m]
    mean_tip_diameter : d_am = d_m + 2 h_am cos δ [m]
    mean_root_diameter : d_fm = d_m − 2 h_fm cos δ [m]
    apex_to_mean_point : R_m cos δ [m], from the pitch apex along the gear's axis to the foot
        of the mean point (the gear node's place)
    virtual_teeth : z_v = z / cos δ [1]
    """

    pitch_angle: float
    outer_pitch_diameter: float
    mean_pitch_diameter: float
    mean_tip_diameter: float
    mean_root_diameter: float
    apex_to_mean_point: float
    virtual_teeth: float


@dataclass(frozen=True)
class BevelConeSummary:
    """Cone data of a bevel pair (ISO 23509; SI, rad).

    Attributes
    ----------
    shaft_angle : Σ [rad]
    outer_transverse_module : m_et [m]
    outer_cone_distance : R_e [m]
    mean_cone_distance : R_m = R_e − b/2 [m]
    gears : (driver, driven) :class:`BevelGearSummary`
    """

    shaft_angle: float
    outer_transverse_module: float
    outer_cone_distance: float
    mean_cone_distance: float
    gears: tuple[BevelGearSummary, BevelGearSummary]


@dataclass(frozen=True)
class PairSummary:
    """Gear and mesh summary of one pair (SI, rad); build with :func:`pair_summary`.

    For a spiral bevel pair the cylindrical quantities are those of the virtual cylindrical
    pair at the mean point (normal module m_mn, helix angle β_m, centre distance a_v), and
    ``bevel`` holds the cone.

    Attributes
    ----------
    kind : ``spur``, ``helical`` or ``spiral_bevel``
    gears : (driver, driven) :class:`GearSummary`
    normal_module : m_n [m] (bevel: m_mn)
    normal_pressure_angle : α_n [rad]
    helix_angle : β [rad] (bevel: β_m)
    face_width : b [m]
    transverse_pressure_angle : α_t [rad]
    centre_distance : a_w [m] (bevel: a_v)
    working_pressure_angle : α_wt [rad]
    transverse_contact_ratio : ε_α [1]
    overlap_ratio : ε_β [1]
    total_contact_ratio : ε_γ = ε_α + ε_β [1]
    bevel : :class:`BevelConeSummary` or None
    """

    kind: str
    gears: tuple[GearSummary, GearSummary]
    normal_module: float
    normal_pressure_angle: float
    helix_angle: float
    face_width: float
    transverse_pressure_angle: float
    centre_distance: float
    working_pressure_angle: float
    transverse_contact_ratio: float
    overlap_ratio: float
    total_contact_ratio: float
    bevel: BevelConeSummary | None = None


def _gear(name: str, teeth, profile: ToothProfile) -> GearSummary:
    return GearSummary(name=name, teeth=int(round(teeth)), profile_shift=profile.profile_shift,
                       reference_diameter=2.0 * profile.reference_radius,
                       tip_diameter=2.0 * profile.tip_radius,
                       root_diameter=2.0 * profile.root_radius,
                       base_diameter=2.0 * profile.base_radius)


def pair_summary(pair: GearPairSpec, names: tuple[str, str] = ("pinion", "wheel")
                 ) -> PairSummary:
    """The gear and mesh summary of ``pair`` (formulas in the module docstring).

    Parameters
    ----------
    pair : :class:`GearPairSpec` (spur, helical or spiral bevel)
    names : (driver, driven) gear names for the table

    Raises
    ------
    GearGeometryError (and subclasses), ValueError
        the geometry the analytic model refuses (interference, contact ratio below 1, ...).
    """
    bevel = None
    spec = pair
    if pair.kind == "spiral_bevel":
        virt = virtual_cylindrical_pair(pair)
        spec = virt.spec
        cone = []
        for i in range(2):
            delta = virt.pitch_angles[i]
            h_am = (pair.addendum_coefficient[i] + pair.profile_shift[i]) * virt.mean_normal_module
            h_fm = (pair.dedendum_coefficient[i] - pair.profile_shift[i]) * virt.mean_normal_module
            d_m = float(virt.mean_pitch_diameters[i])
            cone.append(BevelGearSummary(
                pitch_angle=float(delta),
                outer_pitch_diameter=float(pair.teeth[i] * pair.outer_transverse_module),
                mean_pitch_diameter=d_m,
                mean_tip_diameter=float(d_m + 2.0 * h_am * np.cos(delta)),
                mean_root_diameter=float(d_m - 2.0 * h_fm * np.cos(delta)),
                apex_to_mean_point=float(virt.mean_cone_distance * np.cos(delta)),
                virtual_teeth=float(virt.virtual_teeth[i])))
        bevel = BevelConeSummary(shaft_angle=float(pair.shaft_angle),
                                 outer_transverse_module=float(pair.outer_transverse_module),
                                 outer_cone_distance=float(virt.outer_cone_distance),
                                 mean_cone_distance=float(virt.mean_cone_distance),
                                 gears=(cone[0], cone[1]))
    geom = cylindrical_pair_geometry(spec)
    gears = (_gear(names[0], pair.teeth[0], geom.pinion), _gear(names[1], pair.teeth[1],
                                                                  geom.wheel))
    return PairSummary(
        kind=pair.kind, gears=gears, normal_module=float(spec.normal_module),
        normal_pressure_angle=float(spec.normal_pressure_angle),
        helix_angle=float(spec.helix_angle), face_width=float(spec.face_width),
        transverse_pressure_angle=float(geom.pinion.transverse_pressure_angle),
        centre_distance=geom.centre_distance, working_pressure_angle=geom.working_pressure_angle,
        transverse_contact_ratio=geom.transverse_contact_ratio, overlap_ratio=geom.overlap_ratio,
        total_contact_ratio=geom.total_contact_ratio, bevel=bevel)


#: the per-gear variables of :func:`summary_variables`: field of :class:`GearSummary` or
#: :class:`BevelGearSummary` → result name (the rest keep their field name)
GEAR_FIELD_NAMES = {"teeth": "gear_teeth", "profile_shift": "gear_profile_shift"}


def _gear_fields(cls) -> list[str]:
    return [f.name for f in dataclasses.fields(cls) if f.name != "name"]


def _pair_fields() -> list[str]:
    return [f.name for f in dataclasses.fields(PairSummary)
            if f.name not in ("kind", "gears", "bevel")]


def _cone_fields() -> list[str]:
    return [f.name for f in dataclasses.fields(BevelConeSummary) if f.name != "gears"]


def summary_variables(summary: PairSummary) -> dict[str, tuple]:
    """The summary as result variables: name → (value, per_gear); per-gear values are
    (driver, driven) tuples, the others floats (SI, rad). Bevel cone data only for a bevel
    pair. :func:`summary_from_variables` reads them back."""
    out: dict[str, tuple] = {}
    for field in _gear_fields(GearSummary):
        out[GEAR_FIELD_NAMES.get(field, field)] = (
            tuple(getattr(g, field) for g in summary.gears), True)
    for field in _pair_fields():
        out[field] = (getattr(summary, field), False)
    if summary.bevel is not None:
        for field in _cone_fields():
            out[field] = (getattr(summary.bevel, field), False)
        for field in _gear_fields(BevelGearSummary):
            out[field] = (tuple(getattr(g, field) for g in summary.bevel.gears), True)
    return out


def summary_from_variables(kind: str, names: tuple[str, str], values: Mapping) -> PairSummary:
    """The :class:`PairSummary` of the variables of :func:`summary_variables` (``values``:
    name → the value, a (driver, driven) pair for the per-gear ones), e.g. read from a ste
    stage file."""
    def pair_of(name):
        return tuple(values[name])

    gear_cols = {f: pair_of(GEAR_FIELD_NAMES.get(f, f)) for f in _gear_fields(GearSummary)}
    gears = tuple(GearSummary(name=str(names[i]), **{
        f: (int(v[i]) if f == "teeth" else float(v[i])) for f, v in gear_cols.items()})
        for i in range(2))
    bevel = None
    if kind == "spiral_bevel":
        cone_cols = {f: pair_of(f) for f in _gear_fields(BevelGearSummary)}
        cone = tuple(BevelGearSummary(**{f: float(v[i]) for f, v in cone_cols.items()})
                     for i in range(2))
        bevel = BevelConeSummary(**{f: float(values[f]) for f in _cone_fields()}, gears=cone)
    return PairSummary(kind=kind, gears=gears, bevel=bevel,
                       **{f: float(values[f]) for f in _pair_fields()})


def summary_rows(summary: PairSummary) -> tuple[list[tuple[str, str, str]], list[tuple[str, str]]]:
    """Rows of the summary table, in mm and degrees: per-gear rows (label, driver, driven)
    and pair rows (label, value). The ste stage's log (:func:`format_summary`) and the report
    both show these."""
    g1, g2 = summary.gears
    bevel = summary.bevel
    virtual = "virtual " if bevel is not None else ""

    def mm(v):
        return f"{v * 1e3:.3f}"

    def per_gear(label, get, fmt):
        return (label, fmt(get(g1)), fmt(get(g2)))

    gear_rows = [per_gear("teeth z", lambda g: g.teeth, str),
                 per_gear("profile shift x", lambda g: g.profile_shift, lambda v: f"{v:.4g}")]
    if bevel is not None:
        c1, c2 = bevel.gears
        for label, field, fmt in (
                ("pitch angle δ [°]", "pitch_angle", lambda v: f"{np.degrees(v):.4f}"),
                ("outer pitch diameter d_e [mm]", "outer_pitch_diameter", mm),
                ("mean pitch diameter d_m [mm]", "mean_pitch_diameter", mm),
                ("mean tip diameter d_am [mm]", "mean_tip_diameter", mm),
                ("mean root diameter d_fm [mm]", "mean_root_diameter", mm),
                ("apex to mean point on the axis R_m cos δ [mm]", "apex_to_mean_point", mm),
                ("virtual teeth z_v", "virtual_teeth", lambda v: f"{v:.3f}")):
            gear_rows.append((label, fmt(getattr(c1, field)), fmt(getattr(c2, field))))
    for label, field in (("reference diameter d", "reference_diameter"),
                         ("tip diameter d_a", "tip_diameter"),
                         ("root diameter d_f", "root_diameter"),
                         ("base diameter d_b", "base_diameter")):
        gear_rows.append(per_gear(f"{virtual}{label} [mm]", lambda g, f=field: getattr(g, f), mm))
    module = "mean normal module m_mn" if bevel is not None else "normal module m_n"
    helix = "mean spiral angle β_m" if bevel is not None else "helix angle β"
    pair_rows = [("kind", summary.kind), (f"{module} [mm]", f"{summary.normal_module * 1e3:.4f}"),
                 ("normal pressure angle α_n [°]",
                  f"{np.degrees(summary.normal_pressure_angle):.4f}"),
                 (f"{helix} [°]", f"{np.degrees(summary.helix_angle):.4f}"),
                 ("face width b [mm]", mm(summary.face_width)),
                 ("gear ratio z₂/z₁", f"{g2.teeth / g1.teeth:.5f}")]
    if bevel is not None:
        pair_rows += [("shaft angle Σ [°]", f"{np.degrees(bevel.shaft_angle):.4f}"),
                      ("outer transverse module m_et [mm]",
                       f"{bevel.outer_transverse_module * 1e3:.4f}"),
                      ("outer cone distance R_e [mm]", mm(bevel.outer_cone_distance)),
                      ("mean cone distance R_m [mm]", mm(bevel.mean_cone_distance))]
    centre = "virtual centre distance a_v" if bevel is not None else "centre distance a_w"
    pair_rows += [
        (f"{virtual}transverse pressure angle α_t [°]",
         f"{np.degrees(summary.transverse_pressure_angle):.4f}"),
        (f"{centre} [mm]", mm(summary.centre_distance)),
        (f"{virtual}working pressure angle α_wt [°]",
         f"{np.degrees(summary.working_pressure_angle):.4f}"),
        (f"{virtual}transverse contact ratio ε_α", f"{summary.transverse_contact_ratio:.4f}"),
        (f"{virtual}overlap ratio ε_β", f"{summary.overlap_ratio:.4f}"),
        (f"{virtual}total contact ratio ε_γ = ε_α + ε_β", f"{summary.total_contact_ratio:.4f}"),
    ]
    return gear_rows, pair_rows


def format_summary(summary: PairSummary, title: str) -> str:
    """The summary as a plain-text table (the ste stage's log): ``title``, the per-gear rows
    in two columns (driver, driven), then the pair rows."""
    gear_rows, pair_rows = summary_rows(summary)
    names = [g.name for g in summary.gears]
    width = max(len(r[0]) for r in gear_rows + pair_rows)
    cols = [max(len(names[i]), *(len(r[i + 1]) for r in gear_rows)) for i in range(2)]
    lines = [title, f"  {'':<{width}}  {names[0]:>{cols[0]}}  {names[1]:>{cols[1]}}"]
    lines += [f"  {a:<{width}}  {b:>{cols[0]}}  {c:>{cols[1]}}" for a, b, c in gear_rows]
    lines += [f"  {a:<{width}}  {b}" for a, b in pair_rows]
    return "\n".join(lines)
