"""Model builders shared by the tests/modal suite."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from pipeline.fem.assembly import DofTable, SystemMatrices, assemble
from pipeline.fem.bearing import bearing_matrix, bearing_to_housing
from pipeline.fem.builder import DriveTrainBuilder
from pipeline.fem.mesh_vector import cylindrical_mesh
from pipeline.fem.model import Bearing, Disk, DriveTrain, Material, Mesh, Node, Shaft

STEEL = Material(youngs_modulus=210e9, poisson_ratio=0.3, density=7850.0)


def spur_pair_nodes(r1=0.04, r2=0.1, alpha=0.3490658503988659, k_mesh=1e9, m1=1.2, m2=6.0,
                    bearing=None):
    """Two gear bodies on two element-less shafts (axes +Z, centres on X), one spur mesh
    (alpha [rad], default 20°; radii [m]; k_mesh [N/m]; masses [kg]).

    ``bearing``: 6×6 stiffness, in the shaft's local frame (x = axis), of a ground bearing at
    each gear (None: no bearing).
    Returns (model, geometry, (I1, I2)).
    """
    i1, i2 = 0.5 * m1 * r1**2, 0.5 * m2 * r2**2
    axis = (0.0, 0.0, 1.0)
    c2 = (r1 + r2, 0.0, 0.0)
    nodes = (Node("p", 0.0, (0.0, 0.0, 0.0)), Node("w", 0.0, c2))
    shafts = (Shaft("p", axis, (0.0, 0.0, 0.0), ()), Shaft("w", axis, c2, ()))
    disks = (Disk(0, m1, i1, 0.5 * i1, "pinion"), Disk(1, m2, i2, 0.5 * i2, "wheel"))
    geo = cylindrical_mesh((0.0, 0.0, 0.0), c2, axis, axis, r1, r2, alpha, 0.0, 1, "drive", None)
    bearings = ()
    if bearing is not None:
        kb = bearing_to_housing(np.asarray(bearing, float), axis)
        bearings = tuple(Bearing(n, kb, name=f"b{n}") for n in (0, 1))
    model = DriveTrain(nodes, shafts, disks, bearings, (),
                       (Mesh((0, 1), geo.vector, k_mesh, 0.0, "mesh"),))
    return model, geo, (i1, i2)


def restrict(matrices: SystemMatrices, keep) -> SystemMatrices:
    """SystemMatrices on the DoFs ``keep`` only (the others locked: rows and columns removed)."""
    keep = np.asarray(keep)

    def sub(a):
        return a.tocsr()[keep][:, keep].tocsr()

    d = matrices.dofs
    dofs = DofTable(d.node[keep], d.shaft[keep], d.station[keep], d.position[keep], d.dof[keep])
    return SystemMatrices(
        mass=sub(matrices.mass), stiffness=sub(matrices.stiffness),
        damping=sub(matrices.damping),
        gyroscopic={k: sub(v) for k, v in matrices.gyroscopic.items()},
        mesh_vectors=matrices.mesh_vectors.tocsr()[:, keep].tocsr(),
        mesh_stiffness=matrices.mesh_stiffness, dofs=dofs, mesh_names=matrices.mesh_names,
        bearing_names=matrices.bearing_names)


def overhung_rotor(ip=0.05, idiam=0.026, mass=5.0, length=0.3, diameter=0.03,
                   torsion_frequency=None, elements=2, density_scale=1e-4):
    """Disk at the free end of a (nearly massless) cantilever shaft along +X, clamped at
    station 0 by a rigid ground bearing (1e14 in every direction; torsion optional).

    torsion_frequency : if given [Hz], the clamp's torsional spring is chosen so that the
    disk's torsional frequency (in series with the shaft) is this value; None: clamped.
    Returns (model, matrices).
    """
    mat = replace(STEEL, density=STEEL.density * density_scale)
    b = DriveTrainBuilder()
    b.add_shaft("s", mat, (1.0, 0.0, 0.0), (0.0, 0.0, 0.0), [(length, diameter, 0.0)],
                elements_per_section=elements)
    b.add_disk("s", length, mass, ip, idiam)
    big = 1e14
    if torsion_frequency is None:
        kt_tors = big
    else:
        jp = np.pi * diameter**4 / 32
        shaft_k = STEEL.G * jp / length
        target = (2 * np.pi * torsion_frequency) ** 2 * ip
        if target >= shaft_k:
            raise ValueError("torsional target above the shaft's own torsional stiffness")
        kt_tors = 1.0 / (1.0 / target - 1.0 / shaft_k)
    b.add_bearing("s", 0.0, bearing_matrix(radial=big, axial=big, tilt=big, torsion=kt_tors),
                  name="clamp")
    model = b.build()
    return model, assemble(model)


def lumped_rotor_pair(k_bearing=5e7, k_mesh=8e8, density_scale=1e-6):
    """Two parallel simply supported (quasi-massless) Timoshenko shafts with a spur pair at
    mid-span and end inertias, as a FE DriveTrain; plus its parameters for a lumped model.
    """
    length, d = 0.3, 0.03
    mat = replace(STEEL, density=STEEL.density * density_scale)
    r1, r2, alpha = 0.04, 0.1, np.radians(20.0)
    m1, m2 = 2.0, 8.0
    ip1, ip2 = 0.5 * m1 * r1**2, 0.5 * m2 * r2**2
    i_motor, i_load = 0.02, 0.3
    axis = (0.0, 0.0, 1.0)
    b = DriveTrainBuilder()
    mid = length / 2
    b.add_shaft("p", mat, axis, (0.0, 0.0, 0.0), [(length, d, 0.0)], stations=[mid],
                elements_per_section=4)
    b.add_shaft("w", mat, axis, (r1 + r2, 0.0, 0.0), [(length, d, 0.0)], stations=[mid],
                elements_per_section=4)
    kb = bearing_matrix(radial=k_bearing, axial=1e8)
    for s in ("p", "w"):
        b.add_bearing(s, 0.0, kb, name=f"{s}0")
        b.add_bearing(s, length, kb, name=f"{s}1")
    b.add_disk("p", mid, m1, ip1, 0.5 * ip1, name="pinion")
    b.add_disk("w", mid, m2, ip2, 0.5 * ip2, name="wheel")
    b.add_inertia("p", 0.0, i_motor, name="motor")
    b.add_inertia("w", length, i_load, name="load")
    b.add_cylindrical_mesh(("p", mid), ("w", mid), k_mesh, r1, r2, alpha, name="mesh")
    model = b.build()
    par = dict(length=length, d=d, r1=r1, r2=r2, alpha=alpha, m1=m1, m2=m2, ip1=ip1, ip2=ip2,
               i_motor=i_motor, i_load=i_load, k_bearing=k_bearing, k_mesh=k_mesh)
    return model, assemble(model), par
