"""The drive train of a case as typed, frozen specs in SI: the configuration read once.

:func:`train_spec` turns a validated case configuration (:class:`pipeline.study.cases.Case`
``config``, or the ``model`` stage's slice ``piece["case_config"]``,
:func:`pipeline.study.slices.model_slice`) into a :class:`TrainSpec`, the one input of
:func:`pipeline.study.train.build_drive_train`. The schema validator has filled in every
``default`` of ``config/schema.yaml`` (:func:`pipeline.config.load.validate_schema`), so a
defaulted key is read as ``entry[key]`` and an optional key without a schema default as
``entry.get(key)`` (None when absent); no default is restated here. Every value is in SI:

- angles in rad (θ = π θ_deg / 180 of the ``_deg`` keys: pressure, helix, spiral angle);
- lengths in m, masses in kg, inertias in kg·m², stiffnesses in N/m and N·m/rad, damping in
  N·s/m and N·m·s/rad (docs/equations.md §3);
- bearing and coupling blocks as their 6×6 local matrices
  (:func:`pipeline.fem.bearing.bearing_matrix`: by terms, a term not given is 0, or the full
  ``matrix``), read-only;
- the mesh damping ratio ζ_m resolved: ``meshes.<name>.damping_ratio``, else
  ``damping.mesh_ratio``;
- the mesh lead terms (C_β,1 + C_β,2, f_Hβ,1 + f_Hβ,2, f_ma) [m]: ``lead`` of the model
  stage's slice, else :func:`pipeline.study.layout.mesh_lead_terms`;
- the bevel shaft angle Σ [rad] from the axes (:func:`pipeline.study.layout.bevel_shaft_angle`).

The parts keep the order of the configuration (the builder's node and element order follows
it, so the assembled matrices are the same as from the mapping).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from pipeline.fem.bearing import bearing_matrix
from pipeline.fem.model import Material
from pipeline.study.layout import bevel_shaft_angle, mesh_lead_terms

#: Keys of a bearing stiffness or damping block given by terms (``$defs/stiffness_terms``);
#: a term not given is 0 (:func:`pipeline.fem.bearing.bearing_matrix`'s own zero).
BEARING_TERMS = ("radial", "axial", "tilt", "torsion", "radial_tilt")


@dataclass(frozen=True)
class StationRef:
    """A station of a shaft: ``shaft`` name and ``station`` [m] from its origin."""

    shaft: str
    station: float


@dataclass(frozen=True)
class SectionSpec:
    """One hollow circular shaft section: ``length``, ``outer_diameter``,
    ``inner_diameter`` [m] (0 for a solid section)."""

    length: float
    outer_diameter: float
    inner_diameter: float


@dataclass(frozen=True)
class ShaftSpec:
    """One shaft.

    Attributes
    ----------
    name : str
    material : :class:`pipeline.fem.model.Material` (E [Pa], ν [1], ρ [kg/m³], G [Pa] or None)
    axis : spin-axis direction in the housing frame as configured [1] (the builder normalises)
    origin : housing-frame position of station 0 [m]
    sections : consecutive sections from station 0
    max_element_length : longest shaft element [m]
    elements_per_section : at least this many elements per section, or None
    """

    name: str
    material: Material
    axis: tuple[float, float, float]
    origin: tuple[float, float, float]
    sections: tuple[SectionSpec, ...]
    max_element_length: float
    elements_per_section: int | None


@dataclass(frozen=True)
class GearSpec:
    """One gear: tooth geometry, placement and body (SI, angles in rad).

    Attributes
    ----------
    name, kind : str (kind: ``spur``, ``helical`` or ``spiral_bevel``)
    shaft : str; station : gear centre node [m] (bevel: foot of the mean point on the axis)
    teeth : z [1]; module : normal module m_n (bevel: outer transverse module m_et) [m]
    face_width : b [m]
    pressure_angle : normal pressure angle α_n [rad]
    helix_angle : reference helix angle β [rad] (helical; 0 otherwise)
    spiral_angle : mean spiral angle β_m [rad] (spiral bevel; 0 otherwise)
    hand : ``"left"``, ``"right"``, or None for straight teeth (``hand: none``)
    profile_shift : x [1]; addendum_coefficient : h_aP/m_n [1];
    dedendum_coefficient : h_fP/m_n [1]; tool_tip_radius_coefficient : ρ_fP/m_n [1]
    bore_diameter : rim inner diameter of the body [m]
    material : :class:`pipeline.fem.model.Material`
    mass [kg], polar_inertia, diametral_inertia [kg·m²] : the given body, None when not given
        (then the body follows from the geometry, :func:`pipeline.study.train.gear_body`)
    """

    name: str
    kind: str
    shaft: str
    station: float
    teeth: int
    module: float
    face_width: float
    pressure_angle: float
    helix_angle: float
    spiral_angle: float
    hand: str | None
    profile_shift: float
    addendum_coefficient: float
    dedendum_coefficient: float
    tool_tip_radius_coefficient: float
    bore_diameter: float
    material: Material
    mass: float | None
    polar_inertia: float | None
    diametral_inertia: float | None

    @property
    def is_bevel(self) -> bool:
        """True for a spiral-bevel gear."""
        return self.kind == "spiral_bevel"


@dataclass(frozen=True)
class DiskSpec:
    """One rigid disk: the given body (``mass`` [kg], ``polar_inertia``,
    ``diametral_inertia`` [kg·m²]) or a geometry (``width``, ``outer_diameter``,
    ``inner_diameter`` [m], ``material``); what is not given is None."""

    name: str
    shaft: str
    station: float
    mass: float | None
    polar_inertia: float | None
    diametral_inertia: float | None
    width: float | None
    outer_diameter: float | None
    inner_diameter: float
    material: Material | None

    @property
    def given(self) -> bool:
        """True when mass and both inertias are given (they win over the geometry)."""
        return None not in (self.mass, self.polar_inertia, self.diametral_inertia)


@dataclass(frozen=True)
class InertiaSpec:
    """An external inertia ``polar_inertia`` [kg·m²] on the spin of a shaft station."""

    name: str
    shaft: str
    station: float
    polar_inertia: float


@dataclass(frozen=True, eq=False)
class SupportSpec:
    """A bearing (to ground, or between two shafts) or a coupling (between two shafts).

    Attributes
    ----------
    name : str
    shaft : str; station : [m]
    stiffness : (6, 6) local stiffness [N/m, N/rad, N·m/rad] in the DoF order u, v, w, θx,
        θy, θz of the shaft's local frame (x = spin axis), read-only
    damping : (6, 6) local damping [N·s/m, N·s/rad, N·m·s/rad], read-only
    to : the other shaft station, or None for a bearing to ground

    (``eq=False``: compare the matrices with numpy.)
    """

    name: str
    shaft: str
    station: float
    stiffness: np.ndarray
    damping: np.ndarray
    to: StationRef | None


@dataclass(frozen=True)
class MeshSpec:
    """One gear pair in mesh.

    Attributes
    ----------
    name : str
    driver, driven : :class:`GearSpec` (power flows from the driver)
    flank : ``"drive"`` or ``"coast"``
    slices : S, slices of the mesh element across the face width [1] (1: single point)
    damping_ratio : ζ_m of c_m = 2 ζ_m √(k̄ m_eq) [1], resolved from ``damping.mesh_ratio``
        when the mesh gives none
    lead : (C_β,1 + C_β,2, f_Hβ,1 + f_Hβ,2, f_ma) [m] of the slices (y along +a₁, the
        driver's axis vector; bevel: towards the heel)
    shaft_angle : Σ [rad] of a bevel pair, None for a cylindrical pair
    """

    name: str
    driver: GearSpec
    driven: GearSpec
    flank: str
    slices: int
    damping_ratio: float
    lead: tuple[float, float, float]
    shaft_angle: float | None

    @property
    def face_width(self) -> float:
        """Common face width min(b₁, b₂) [m] over which the slices lie."""
        return min(self.driver.face_width, self.driven.face_width)


@dataclass(frozen=True)
class OperatingSpec:
    """Where the input torque enters and the output reaction is taken, and ``rotation``: +1
    when the input shaft turns positively about its axis vector, −1 otherwise."""

    input: StationRef
    output: StationRef
    rotation: int


@dataclass(frozen=True)
class TrainSpec:
    """The drive train of one case (SI), every part in the order of the configuration.

    ``case`` names the case in configuration errors (None outside a study).
    """

    shafts: tuple[ShaftSpec, ...]
    gears: tuple[GearSpec, ...]
    disks: tuple[DiskSpec, ...]
    inertias: tuple[InertiaSpec, ...]
    bearings: tuple[SupportSpec, ...]
    couplings: tuple[SupportSpec, ...]
    meshes: tuple[MeshSpec, ...]
    operating: OperatingSpec
    case: str | None = None

    def gear(self, name: str) -> GearSpec:
        """The gear called ``name`` (KeyError when there is none)."""
        return _named(self.gears, name, "gear")

    def shaft(self, name: str) -> ShaftSpec:
        """The shaft called ``name`` (KeyError when there is none)."""
        return _named(self.shafts, name, "shaft")

    def mesh(self, name: str) -> MeshSpec:
        """The mesh called ``name`` (KeyError when there is none)."""
        return _named(self.meshes, name, "mesh")


def _named(parts: tuple, name: str, kind: str):
    for part in parts:
        if part.name == name:
            return part
    raise KeyError(f"no {kind} named {name!r}")


# --------------------------------------------------------------------------------------------
# From the validated configuration
# --------------------------------------------------------------------------------------------


def material(entry: Mapping) -> Material:
    """A material of the config (Pa, 1, kg/m³; ``shear_modulus`` None when not given) as the
    pipeline's one material type :class:`pipeline.fem.model.Material`."""
    return Material(youngs_modulus=entry["youngs_modulus"],
                    poisson_ratio=entry["poisson_ratio"], density=entry["density"],
                    shear_modulus=entry.get("shear_modulus"))


def stiffness_block(entry: Mapping) -> np.ndarray:
    """Read-only 6×6 local matrix of a bearing stiffness or damping block (the full
    ``matrix``, or the terms of :data:`BEARING_TERMS`, each 0 when not given)."""
    if "matrix" in entry:
        block = bearing_matrix(matrix=entry["matrix"])
    else:
        block = bearing_matrix(**{key: entry[key] for key in BEARING_TERMS if key in entry})
    block.setflags(write=False)
    return block


def lead_terms(mesh: Mapping) -> tuple[float, float, float]:
    """(C_β,1 + C_β,2, f_Hβ,1 + f_Hβ,2, f_ma) [m] of a mesh element's slices: ``lead`` of the
    model stage's config slice, else :func:`pipeline.study.layout.mesh_lead_terms`."""
    crown, slope, fma = mesh["lead"] if "lead" in mesh else mesh_lead_terms(mesh)
    return float(crown), float(slope), float(fma)


def _ref(entry: Mapping) -> StationRef:
    return StationRef(entry["shaft"], float(entry["station"]))


def _vector(value) -> tuple[float, float, float]:
    x, y, z = (float(v) for v in value)
    return x, y, z


def _shaft(name: str, entry: Mapping, materials: Mapping) -> ShaftSpec:
    return ShaftSpec(
        name=name, material=material(materials[entry["material"]]),
        axis=_vector(entry["axis"]), origin=_vector(entry["origin"]),
        sections=tuple(SectionSpec(float(s["length"]), float(s["outer_diameter"]),
                                   float(s["inner_diameter"])) for s in entry["sections"]),
        max_element_length=float(entry["max_element_length"]),
        elements_per_section=entry.get("elements_per_section"),
    )


def _optional(entry: Mapping, key: str) -> float | None:
    value = entry.get(key)
    return None if value is None else float(value)


def _gear(name: str, entry: Mapping, materials: Mapping) -> GearSpec:
    return GearSpec(
        name=name, kind=entry["kind"], shaft=entry["shaft"], station=float(entry["station"]),
        teeth=int(entry["teeth"]), module=float(entry["module"]),
        face_width=float(entry["face_width"]),
        pressure_angle=math.radians(entry["pressure_angle_deg"]),
        helix_angle=math.radians(entry["helix_angle_deg"]),
        spiral_angle=math.radians(entry["spiral_angle_deg"]),
        hand=None if entry["hand"] == "none" else entry["hand"],
        profile_shift=float(entry["profile_shift"]),
        addendum_coefficient=float(entry["addendum_coefficient"]),
        dedendum_coefficient=float(entry["dedendum_coefficient"]),
        tool_tip_radius_coefficient=float(entry["tool_tip_radius_coefficient"]),
        bore_diameter=float(entry["bore_diameter"]),
        material=material(materials[entry["material"]]),
        mass=_optional(entry, "mass"), polar_inertia=_optional(entry, "polar_inertia"),
        diametral_inertia=_optional(entry, "diametral_inertia"),
    )


def _disk(name: str, entry: Mapping, materials: Mapping) -> DiskSpec:
    return DiskSpec(
        name=name, shaft=entry["shaft"], station=float(entry["station"]),
        mass=_optional(entry, "mass"), polar_inertia=_optional(entry, "polar_inertia"),
        diametral_inertia=_optional(entry, "diametral_inertia"),
        width=_optional(entry, "width"), outer_diameter=_optional(entry, "outer_diameter"),
        inner_diameter=float(entry["inner_diameter"]),
        material=material(materials[entry["material"]]) if "material" in entry else None,
    )


def _support(name: str, entry: Mapping) -> SupportSpec:
    return SupportSpec(name=name, shaft=entry["shaft"], station=float(entry["station"]),
                       stiffness=stiffness_block(entry["stiffness"]),
                       damping=stiffness_block(entry["damping"]),
                       to=_ref(entry["to"]) if "to" in entry else None)


def _mesh(name: str, entry: Mapping, config: Mapping, gears: Mapping[str, GearSpec],
          mesh_ratio: float) -> MeshSpec:
    driver, driven = gears[entry["driver"]], gears[entry["driven"]]
    ratio = entry.get("damping_ratio")
    shaft_angle = (bevel_shaft_angle(config, config["gears"][entry["driver"]],
                                     config["gears"][entry["driven"]])
                   if driver.is_bevel else None)
    return MeshSpec(name=name, driver=driver, driven=driven, flank=entry["flank"],
                    slices=int(entry["slices"]),
                    damping_ratio=float(mesh_ratio if ratio is None else ratio),
                    lead=lead_terms(entry), shaft_angle=shaft_angle)


def train_spec(config: Mapping, case: str | None = None) -> TrainSpec:
    """The drive train of a validated case configuration as a :class:`TrainSpec` (SI).

    Parameters
    ----------
    config : mapping
        A case configuration with the schema defaults filled in (:class:`Case` ``config``,
        user units: deg, rpm), or the ``model`` stage's slice ``case_config``.
    case : str, optional
        The case's name, for configuration errors of the drive train.
    """
    materials = config["materials"]
    gears = {name: _gear(name, entry, materials) for name, entry in config["gears"].items()}
    op = config["operating"]
    return TrainSpec(
        shafts=tuple(_shaft(n, e, materials) for n, e in config["shafts"].items()),
        gears=tuple(gears.values()),
        disks=tuple(_disk(n, e, materials) for n, e in config["disks"].items()),
        inertias=tuple(InertiaSpec(n, e["shaft"], float(e["station"]),
                                   float(e["polar_inertia"]))
                       for n, e in config["inertias"].items()),
        bearings=tuple(_support(n, e) for n, e in config["bearings"].items()),
        couplings=tuple(_support(n, e) for n, e in config["couplings"].items()),
        meshes=tuple(_mesh(n, e, config, gears, config["damping"]["mesh_ratio"])
                     for n, e in config["meshes"].items()),
        operating=OperatingSpec(_ref(op["input"]), _ref(op["output"]),
                                1 if op["rotation"] == "positive" else -1),
        case=case,
    )
