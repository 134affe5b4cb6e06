"""The finite-element drive train of a case: the config's parts as a
:class:`pipeline.fem.model.DriveTrain` in the housing frame (SI).

The study's shafts, gears, disks, bearings, couplings, inertias and meshes become builder
calls of :class:`pipeline.fem.builder.DriveTrainBuilder`, with the mean mesh stiffnesses k̄
given by the caller (the ``stiffness`` stage's at a torque, or a nominal value for the support
check of :func:`pipeline.study.checks.check_supports`). Gear bodies are rigid disks from the
gear geometry unless mass and inertias are given: an annulus from the root diameter to the
bore over the face width (cylindrical gears) or from the mean root diameter to the bore (bevel
gears), teeth neglected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pipeline.config.errors import ConfigError
from pipeline.fem.bearing import bearing_matrix
from pipeline.fem.builder import DriveTrainBuilder
from pipeline.fem.disk import annulus_inertia
from pipeline.fem.model import DriveTrain, Material
from pipeline.gears import geometry
from pipeline.study.layout import bevel_shaft_angle, mesh_lead_terms


@dataclass(frozen=True)
class BuiltModel:
    """A drive train built from a case and what the stages need to read it.

    Attributes
    ----------
    model : DriveTrain
    mesh_geometry : dict mesh name → :class:`pipeline.fem.mesh_vector.MeshGeometry`
    drive_sense : dict shaft name → ±1, sense of rotation about the shaft's axis vector
    input_node, output_node : int
    load_sense : +1 when the input torque acts in the drive sense (``flank: drive``, power
        from input to output), −1 on the coast flanks (the input torque opposes the rotation,
        power flows back from the output); the torque applied at the input node about its
        axis vector is ``drive_sense[input shaft] × load_sense × T``
    """

    model: DriveTrain
    mesh_geometry: dict = field(default_factory=dict)
    drive_sense: dict = field(default_factory=dict)
    input_node: int = 0
    output_node: int = 0
    load_sense: int = 1

    def input_torque(self, torque: float) -> float:
        """Signed input torque about the input shaft's axis vector [N·m] for the
        configured torque magnitude ``torque`` [N·m] (drive sense × load sense)."""
        return self.drive_sense[self.model.nodes[self.input_node].shaft] * self.load_sense \
            * float(torque)


def material(entry: dict) -> Material:
    """A material of the config (Pa, 1, kg/m³) as the pipeline's one material type
    (:class:`pipeline.gears.spec.Material`, which the ste stage builds from the same entries)."""
    return Material(youngs_modulus=entry["youngs_modulus"],
                    poisson_ratio=entry["poisson_ratio"], density=entry["density"],
                    shear_modulus=entry.get("shear_modulus"))


def _stations(config: dict) -> dict[str, list[float]]:
    """Every station where a node is needed, per shaft."""
    out: dict[str, list[float]] = {name: [] for name in config["shafts"]}
    for kind in ("gears", "disks", "bearings", "inertias", "couplings"):
        for entry in config.get(kind, {}).values():
            out[entry["shaft"]].append(float(entry["station"]))
            if "to" in entry:
                out[entry["to"]["shaft"]].append(float(entry["to"]["station"]))
    for key in ("input", "output"):
        ref = config["operating"][key]
        out[ref["shaft"]].append(float(ref["station"]))
    return out


def gear_body(gear: dict, mat: dict) -> tuple[float, float, float]:
    """Mass [kg], polar and diametral inertia [kg·m²] of a gear body.

    Given values win; otherwise an annulus from the root diameter (cylindrical) or the mean
    root diameter (bevel, at the mean point) to the bore, over the face width.
    """
    if all(k in gear for k in ("mass", "polar_inertia", "diametral_inertia")):
        return gear["mass"], gear["polar_inertia"], gear["diametral_inertia"]
    dedendum = gear.get("dedendum_coefficient", 1.25)
    if gear["kind"] == "spiral_bevel":
        raise ValueError("bevel gear bodies need the mate: use bevel_gear_body")
    beta = math.radians(gear.get("helix_angle_deg", 0.0))
    pitch = 2.0 * geometry.pitch_radius(gear["teeth"], gear["module"], beta)
    root = pitch - 2.0 * gear["module"] * (dedendum - gear.get("profile_shift", 0.0))
    mass, ip, idiam = annulus_inertia(gear["face_width"], root, gear.get("bore_diameter", 0.0),
                                      mat["density"])
    return _given_or(gear, mass, ip, idiam)


def bevel_gear_body(gear: dict, mate: dict, mat: dict, shaft_angle: float, is_pinion: bool):
    """Mass and inertias of a bevel gear body: annulus at the mean point (see module doc)."""
    z1, z2 = (gear["teeth"], mate["teeth"]) if is_pinion else (mate["teeth"], gear["teeth"])
    rm1, rm2 = geometry.bevel_mean_radii(z1, z2, gear["module"], gear["face_width"], shaft_angle)
    outer_cone, mean_cone = geometry.bevel_cone_distances(z1, z2, gear["module"],
                                                          gear["face_width"], shaft_angle)
    mean_normal_module = gear["module"] * mean_cone / outer_cone * math.cos(
        math.radians(gear.get("spiral_angle_deg", 0.0)))
    mean_pitch = 2.0 * (rm1 if is_pinion else rm2)
    root = mean_pitch - 2.0 * gear.get("dedendum_coefficient", 1.25) * mean_normal_module
    mass, ip, idiam = annulus_inertia(gear["face_width"], root, gear.get("bore_diameter", 0.0),
                                      mat["density"])
    return _given_or(gear, mass, ip, idiam)


def _given_or(gear: dict, mass: float, ip: float, idiam: float) -> tuple[float, float, float]:
    return (gear.get("mass", mass), gear.get("polar_inertia", ip),
            gear.get("diametral_inertia", idiam))


def _terms(entry: dict) -> np.ndarray:
    """6×6 local matrix of a bearing stiffness or damping block."""
    if "matrix" in entry:
        return bearing_matrix(matrix=entry["matrix"])
    return bearing_matrix(radial=entry.get("radial", 0.0), axial=entry.get("axial", 0.0),
                          tilt=entry.get("tilt", 0.0), torsion=entry.get("torsion", 0.0),
                          radial_tilt=entry.get("radial_tilt", 0.0))


def build_drive_train(config: dict, mean_stiffness: dict[str, float],
                      case: str | None = None,
                      contact: dict[str, tuple] | None = None) -> BuiltModel:
    """The drive train of a merged case configuration (user units: deg, rpm) in SI.

    Parameters
    ----------
    config : dict
        A validated case configuration (:class:`pipeline.study.cases.Case` ``config``).
    mean_stiffness : dict mesh name → k̄ [N/m]
        Mean mesh stiffness along each mesh's STE direction at this torque.
    contact : dict mesh name → (shares (S,), gaps (S,) [m]), optional
        Slice stiffness shares and static separations of the distributed meshes whose rows
        come from the tooth contact (:func:`face_contact`); they replace the uniform shares
        and the lead gaps of those meshes.
    """
    builder = DriveTrainBuilder()
    stations = _stations(config)
    for name, shaft in config["shafts"].items():
        builder.add_shaft(
            name, material(config["materials"][shaft["material"]]), shaft["axis"],
            shaft["origin"],
            [(s["length"], s["outer_diameter"], s.get("inner_diameter", 0.0))
             for s in shaft["sections"]],
            stations=stations[name], max_element_length=shaft.get("max_element_length"),
            elements_per_section=shaft.get("elements_per_section"),
        )
    shaft_angles = {}
    for mesh_name, mesh in config["meshes"].items():
        g1, g2 = config["gears"][mesh["driver"]], config["gears"][mesh["driven"]]
        if g1["kind"] == "spiral_bevel":
            shaft_angles[mesh_name] = bevel_shaft_angle(config, g1, g2)
    bevel_role = {}
    for mesh_name, mesh in config["meshes"].items():
        if mesh_name in shaft_angles:
            bevel_role[mesh["driver"]] = (mesh["driven"], shaft_angles[mesh_name], True)
            bevel_role[mesh["driven"]] = (mesh["driver"], shaft_angles[mesh_name], False)
    for name, gear in config["gears"].items():
        mat = config["materials"][gear["material"]]
        if name in bevel_role:
            mate, sigma, is_pinion = bevel_role[name]
            body = bevel_gear_body(gear, config["gears"][mate], mat, sigma, is_pinion)
        elif gear["kind"] == "spiral_bevel":
            raise ConfigError(f"gears.{name}", name, "a bevel gear must be in a mesh", case)
        else:
            body = gear_body(gear, mat)
        builder.add_disk(gear["shaft"], gear["station"], *body, name=name)
    for name, disk in config.get("disks", {}).items():
        if all(k in disk for k in ("mass", "polar_inertia", "diametral_inertia")):
            body = (disk["mass"], disk["polar_inertia"], disk["diametral_inertia"])
        else:
            body = annulus_inertia(disk["width"], disk["outer_diameter"],
                                   disk.get("inner_diameter", 0.0),
                                   config["materials"][disk["material"]]["density"])
        builder.add_disk(disk["shaft"], disk["station"], *body, name=name)
    for name, inertia in config.get("inertias", {}).items():
        builder.add_inertia(inertia["shaft"], inertia["station"], inertia["polar_inertia"], name)
    for kind in ("bearings", "couplings"):
        for name, entry in config.get(kind, {}).items():
            to = (entry["to"]["shaft"], entry["to"]["station"]) if "to" in entry else None
            builder.add_bearing(entry["shaft"], entry["station"], _terms(entry["stiffness"]),
                                _terms(entry.get("damping", {})), to=to, name=name)
    sense = {config["operating"]["input"]["shaft"]:
             1 if config["operating"].get("rotation", "positive") == "positive" else -1}
    geometries = {}
    pending = dict(config["meshes"])
    mesh_ratio = config.get("damping", {}).get("mesh_ratio", 0.0)
    while pending:
        ready = [n for n, m in pending.items() if config["gears"][m["driver"]]["shaft"] in sense]
        if not ready:  # config.check_case refuses such trains before this point
            raise ConfigError(f"meshes.{next(iter(pending))}.driver", None,
                                  "not driven from the input shaft", case)
        for mesh_name in ready:
            mesh = pending.pop(mesh_name)
            geo = _add_mesh(builder, config, mesh_name, mesh, sense, mean_stiffness[mesh_name],
                            mesh.get("damping_ratio", mesh_ratio),
                            shaft_angles.get(mesh_name), (contact or {}).get(mesh_name))
            geometries[mesh_name] = geo
            driver_shaft = config["gears"][mesh["driver"]]["shaft"]
            driven_shaft = config["gears"][mesh["driven"]]["shaft"]
            sense[driven_shaft] = sense[driver_shaft] * int(np.sign(geo.ratio))
    model = builder.build()
    op = config["operating"]
    # one flank for the whole train (config.check_case): coast reverses the input torque
    coast = any(m.get("flank", "drive") == "coast" for m in config["meshes"].values())
    return BuiltModel(model, geometries, sense,
                      model.node_index(op["input"]["shaft"], op["input"]["station"]),
                      model.node_index(op["output"]["shaft"], op["output"]["station"]),
                      -1 if coast else 1)


def lead_terms(mesh: dict) -> tuple[float, float, float]:
    """(C_β,1 + C_β,2, f_Hβ,1 + f_Hβ,2, f_ma) [m] of a mesh element's slices (y = face
    position along +a₁, the driver's axis vector; bevel: towards the heel): ``lead`` of a
    stage's config slice, else :func:`pipeline.study.layout.mesh_lead_terms` of the mesh."""
    crown, slope, fma = mesh["lead"] if "lead" in mesh else mesh_lead_terms(mesh)
    return float(crown), float(slope), float(fma)


def _add_mesh(builder, config, name, mesh, sense, stiffness, damping_ratio, shaft_angle,
              contact=None):
    g1, g2 = config["gears"][mesh["driver"]], config["gears"][mesh["driven"]]
    count = int(mesh.get("slices", 1))
    distributed = dict(slices=count, face_width=min(g1["face_width"], g2["face_width"]),
                       lead=lead_terms(mesh)) if count > 1 else {}
    if contact is not None:
        distributed.update(lead=(0.0, 0.0, 0.0), contact=contact)
    driver = (g1["shaft"], g1["station"])
    driven = (g2["shaft"], g2["station"])
    drive_sense = sense[g1["shaft"]]
    alpha_n = math.radians(g1["pressure_angle_deg"])
    hand = None if g1.get("hand", "none") == "none" else g1["hand"]
    flank = mesh.get("flank", "drive")
    if shaft_angle is not None:
        _, mean_cone = geometry.bevel_cone_distances(g1["teeth"], g2["teeth"], g1["module"],
                                                     g1["face_width"], shaft_angle)
        beta_m = math.radians(g1.get("spiral_angle_deg", 0.0))
        return builder.add_bevel_mesh(
            driver, driven, stiffness, g1["teeth"], g2["teeth"], mean_cone, alpha_n, beta_m,
            hand=hand if beta_m > 0 else None, thrust=None if beta_m > 0 else 1,
            drive_sense=drive_sense, flank=flank, damping_ratio=damping_ratio, name=name,
            **distributed,
        )
    beta = math.radians(g1.get("helix_angle_deg", 0.0))
    rb1 = geometry.base_radius(g1["teeth"], g1["module"], alpha_n, beta)
    rb2 = geometry.base_radius(g2["teeth"], g2["module"], alpha_n, beta)
    # operating pitch radii and pressure angle at the actual centre distance a (the
    # configuration check holds a to the operating centre distance, profile shifts included):
    # r_wi = a r_bi/(r_b1 + r_b2), cos α_wt = (r_b1 + r_b2)/a
    c1 = builder.position(*driver)
    c2 = builder.position(*driven)
    a1 = builder.axis(g1["shaft"])
    offset = c2 - c1
    distance = float(np.linalg.norm(offset - (offset @ a1) * a1))
    r1, r2 = distance * rb1 / (rb1 + rb2), distance * rb2 / (rb1 + rb2)
    alpha_actual = math.acos((rb1 + rb2) / distance)
    return builder.add_cylindrical_mesh(
        driver, driven, stiffness, r1, r2, alpha_actual,
        float(geometry.base_helix_angle(alpha_n, beta)), drive_sense, flank, hand,
        axial_offset=float(offset @ a1) / 2.0, damping_ratio=damping_ratio, name=name,
        **distributed,
    )
