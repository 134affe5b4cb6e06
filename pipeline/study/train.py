"""The finite-element drive train of a case: its typed spec as a
:class:`pipeline.fem.model.DriveTrain` in the housing frame (SI).

The shafts, gears, disks, bearings, couplings, inertias and meshes of a
:class:`pipeline.study.train_spec.TrainSpec` (the case configuration read once, defaults
applied by the schema, angles in rad) become builder calls of
:class:`pipeline.fem.builder.DriveTrainBuilder`, with the mean mesh stiffnesses k̄ given by the
caller (the ``stiffness`` stage's at a torque, or a nominal value for the support check of
:func:`pipeline.study.checks.check_supports`). Gear bodies are rigid disks from the
gear geometry unless mass and inertias are given: an annulus from the root diameter to the
bore over the face width (cylindrical gears) or from the mean root diameter to the bore (bevel
gears), teeth neglected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pipeline.config.errors import ConfigError
from pipeline.fem.builder import DriveTrainBuilder
from pipeline.fem.disk import annulus_inertia
from pipeline.fem.model import DriveTrain
from pipeline.gears import geometry
from pipeline.study.train_spec import DiskSpec, GearSpec, MeshSpec, SupportSpec, TrainSpec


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


def _stations(spec: TrainSpec) -> dict[str, list[float]]:
    """Every station [m] where a node is needed, per shaft."""
    out: dict[str, list[float]] = {shaft.name: [] for shaft in spec.shafts}
    for parts in (spec.gears, spec.disks, spec.bearings, spec.inertias, spec.couplings):
        for part in parts:
            out[part.shaft].append(part.station)
            if isinstance(part, SupportSpec) and part.to is not None:
                out[part.to.shaft].append(part.to.station)
    for ref in (spec.operating.input, spec.operating.output):
        out[ref.shaft].append(ref.station)
    return out


def gear_body(gear: GearSpec) -> tuple[float, float, float]:
    """Mass [kg], polar and diametral inertia [kg·m²] of a cylindrical gear body.

    Given values win; otherwise an annulus from the root diameter
    d_f = 2 r(z, m_n, β) − 2 m_n (h_fP/m_n − x) (:func:`pipeline.gears.geometry.pitch_radius`)
    to the bore, over the face width (:func:`pipeline.fem.disk.annulus_inertia`).
    """
    if None not in (gear.mass, gear.polar_inertia, gear.diametral_inertia):
        return gear.mass, gear.polar_inertia, gear.diametral_inertia
    if gear.is_bevel:
        raise ValueError("bevel gear bodies need the mate: use bevel_gear_body")
    pitch = 2.0 * geometry.pitch_radius(gear.teeth, gear.module, gear.helix_angle)
    root = pitch - 2.0 * gear.module * (gear.dedendum_coefficient - gear.profile_shift)
    return _given_or(gear, *annulus_inertia(gear.face_width, root, gear.bore_diameter,
                                            gear.material.density))


def bevel_gear_body(gear: GearSpec, mate: GearSpec, shaft_angle: float,
                    is_pinion: bool) -> tuple[float, float, float]:
    """Mass [kg], polar and diametral inertia [kg·m²] of a bevel gear body at shaft angle Σ
    [rad]: given values win; otherwise an annulus at the mean point from the mean root
    diameter d_m − 2 (h_fP/m_n) m_mn, m_mn = m_et (R_m/R_e) cos β_m
    (:func:`pipeline.gears.geometry.bevel_mean_radii`, ``bevel_cone_distances``), to the bore
    over the face width."""
    z1, z2 = (gear.teeth, mate.teeth) if is_pinion else (mate.teeth, gear.teeth)
    rm1, rm2 = geometry.bevel_mean_radii(z1, z2, gear.module, gear.face_width, shaft_angle)
    outer_cone, mean_cone = geometry.bevel_cone_distances(z1, z2, gear.module,
                                                          gear.face_width, shaft_angle)
    mean_normal_module = gear.module * mean_cone / outer_cone * math.cos(gear.spiral_angle)
    mean_pitch = 2.0 * (rm1 if is_pinion else rm2)
    root = mean_pitch - 2.0 * gear.dedendum_coefficient * mean_normal_module
    return _given_or(gear, *annulus_inertia(gear.face_width, root, gear.bore_diameter,
                                            gear.material.density))


def _given_or(gear: GearSpec, mass: float, ip: float,
              idiam: float) -> tuple[float, float, float]:
    """The given body values of ``gear`` where they are given, the computed ones elsewhere."""
    return (mass if gear.mass is None else gear.mass,
            ip if gear.polar_inertia is None else gear.polar_inertia,
            idiam if gear.diametral_inertia is None else gear.diametral_inertia)


def _disk_body(disk: DiskSpec) -> tuple[float, float, float]:
    """Mass [kg] and inertias [kg·m²] of a rigid disk: the given ones, else the annulus."""
    if disk.given:
        return disk.mass, disk.polar_inertia, disk.diametral_inertia
    return annulus_inertia(disk.width, disk.outer_diameter, disk.inner_diameter,
                           disk.material.density)


def build_drive_train(spec: TrainSpec, mean_stiffness: dict[str, float],
                      contact: dict[str, tuple] | None = None) -> BuiltModel:
    """The drive train of a case's :class:`pipeline.study.train_spec.TrainSpec` (SI).

    Parameters
    ----------
    spec : TrainSpec
        The case's drive train (:func:`pipeline.study.train_spec.train_spec` of a validated
        case configuration).
    mean_stiffness : dict mesh name → k̄ [N/m]
        Mean mesh stiffness along each mesh's STE direction at this torque.
    contact : dict mesh name → (shares (S,), gaps (S,) [m]), optional
        Slice stiffness shares and static separations of the distributed meshes whose rows
        come from the tooth contact (:func:`pipeline.stages.model.face_contact`); they replace
        the uniform shares and the lead gaps of those meshes.
    """
    builder = DriveTrainBuilder()
    stations = _stations(spec)
    for shaft in spec.shafts:
        builder.add_shaft(
            shaft.name, shaft.material, shaft.axis, shaft.origin,
            [(s.length, s.outer_diameter, s.inner_diameter) for s in shaft.sections],
            stations=stations[shaft.name], max_element_length=shaft.max_element_length,
            elements_per_section=shaft.elements_per_section,
        )
    bevel_role = {}
    for mesh in spec.meshes:
        if mesh.shaft_angle is not None:
            bevel_role[mesh.driver.name] = (mesh.driven, mesh.shaft_angle, True)
            bevel_role[mesh.driven.name] = (mesh.driver, mesh.shaft_angle, False)
    for gear in spec.gears:
        if gear.name in bevel_role:
            body = bevel_gear_body(gear, *bevel_role[gear.name])
        elif gear.is_bevel:
            raise ConfigError(f"gears.{gear.name}", gear.name, "a bevel gear must be in a mesh",
                              spec.case)
        else:
            body = gear_body(gear)
        builder.add_disk(gear.shaft, gear.station, *body, name=gear.name)
    for disk in spec.disks:
        builder.add_disk(disk.shaft, disk.station, *_disk_body(disk), name=disk.name)
    for inertia in spec.inertias:
        builder.add_inertia(inertia.shaft, inertia.station, inertia.polar_inertia, inertia.name)
    for support in (*spec.bearings, *spec.couplings):
        to = None if support.to is None else (support.to.shaft, support.to.station)
        builder.add_bearing(support.shaft, support.station, support.stiffness, support.damping,
                            to=to, name=support.name)
    op = spec.operating
    sense = {op.input.shaft: op.rotation}
    geometries = {}
    pending = list(spec.meshes)
    while pending:
        ready = [m for m in pending if m.driver.shaft in sense]
        if not ready:  # config.check_case refuses such trains before this point
            raise ConfigError(f"meshes.{pending[0].name}.driver", None,
                              "not driven from the input shaft", spec.case)
        for mesh in ready:
            pending.remove(mesh)
            geo = _add_mesh(builder, mesh, sense, mean_stiffness[mesh.name],
                            (contact or {}).get(mesh.name))
            geometries[mesh.name] = geo
            sense[mesh.driven.shaft] = sense[mesh.driver.shaft] * int(np.sign(geo.ratio))
    model = builder.build()
    # one flank for the whole train (config.check_case): coast reverses the input torque
    coast = any(m.flank == "coast" for m in spec.meshes)
    return BuiltModel(model, geometries, sense,
                      model.node_index(op.input.shaft, op.input.station),
                      model.node_index(op.output.shaft, op.output.station),
                      -1 if coast else 1)


def _add_mesh(builder: DriveTrainBuilder, mesh: MeshSpec, sense: dict[str, int],
              stiffness: float, contact: tuple | None = None):
    """Add one mesh element (k̄ [N/m], ζ_m of the spec) and return its geometry: a bevel
    mesh at its mean cone distance, a cylindrical mesh at the operating pitch radii."""
    g1, g2 = mesh.driver, mesh.driven
    distributed = dict(slices=mesh.slices, face_width=mesh.face_width,
                       lead=mesh.lead) if mesh.slices > 1 else {}
    if contact is not None:
        distributed.update(lead=(0.0, 0.0, 0.0), contact=contact)
    driver = (g1.shaft, g1.station)
    driven = (g2.shaft, g2.station)
    drive_sense = sense[g1.shaft]
    alpha_n = g1.pressure_angle
    if mesh.shaft_angle is not None:
        _, mean_cone = geometry.bevel_cone_distances(g1.teeth, g2.teeth, g1.module,
                                                     g1.face_width, mesh.shaft_angle)
        beta_m = g1.spiral_angle
        return builder.add_bevel_mesh(
            driver, driven, stiffness, g1.teeth, g2.teeth, mean_cone, alpha_n, beta_m,
            hand=g1.hand if beta_m > 0 else None, thrust=None if beta_m > 0 else 1,
            drive_sense=drive_sense, flank=mesh.flank, damping_ratio=mesh.damping_ratio,
            name=mesh.name, **distributed,
        )
    beta = g1.helix_angle
    rb1 = geometry.base_radius(g1.teeth, g1.module, alpha_n, beta)
    rb2 = geometry.base_radius(g2.teeth, g2.module, alpha_n, beta)
    # operating pitch radii and pressure angle at the actual centre distance a (the
    # configuration check holds a to the operating centre distance, profile shifts included):
    # r_wi = a r_bi/(r_b1 + r_b2), cos α_wt = (r_b1 + r_b2)/a
    c1 = builder.position(*driver)
    c2 = builder.position(*driven)
    a1 = builder.axis(g1.shaft)
    offset = c2 - c1
    distance = float(np.linalg.norm(offset - (offset @ a1) * a1))
    r1, r2 = distance * rb1 / (rb1 + rb2), distance * rb2 / (rb1 + rb2)
    alpha_actual = math.acos((rb1 + rb2) / distance)
    return builder.add_cylindrical_mesh(
        driver, driven, stiffness, r1, r2, alpha_actual,
        float(geometry.base_helix_angle(alpha_n, beta)), drive_sense, mesh.flank, g1.hand,
        axial_offset=float(offset @ a1) / 2.0, damping_ratio=mesh.damping_ratio,
        name=mesh.name, **distributed,
    )
