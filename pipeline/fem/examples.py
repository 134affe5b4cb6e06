"""Generated drive-train models for tests, benchmarks and other stages' regression checks.

* :func:`two_shaft_helical` — the synthetic two-shaft helical pair B4 of docs/validation.md
  §3 (shafts, bearings, gears, end inertias, mesh), here with Timoshenko shaft elements.
* :func:`gear_chain` — a chain of parallel shafts, each meshing with the next (any size; used
  for the ≥ 5,000-DoF assembly benchmark).

Both return ``(model, info)`` with ``info`` a dict of the names/nodes a caller needs (input and
output nodes, mesh geometries).
"""

from __future__ import annotations

import numpy as np

from .bearing import bearing_matrix
from .builder import DriveTrainBuilder
from .frames import unit
from .mesh_vector import cylindrical_mesh
from .model import DriveTrain, Material

STEEL = Material(youngs_modulus=210e9, poisson_ratio=0.3, density=7850.0)


def two_shaft_helical(
    elements: int = 24,
    mesh_stiffness: float = 1.5e9,
    helix_angle_deg: float = 15.0,
    shear: bool = True,
    rotary_inertia: bool = True,
) -> tuple[DriveTrain, dict]:
    """Model B4 (docs/validation.md §3): L = 0.4 m shafts (d = 50 / 70 mm, steel), bearings at nodes
    2 and 22 (k_r = 3e8 N/m, k_a = 1e8 N/m, tilt 1e4 N·m/rad, torsion free), gears at node 12
    (pinion 1.5 kg, R = 45 mm; wheel 10 kg, R = 120 mm; I_p = mR²/2, I_d = I_p/2), end disks 5 kg /
    I_p = 0.05 kg·m² (pinion shaft, station 0) and 20 kg / 0.5 kg·m² (wheel shaft, station L),
    αn = 20°, β = 15° (right-hand pinion), centre line along +X, axes along +Z.

    Parameters
    ----------
    elements : elements per shaft (even; bearings and gears sit at fractions 2/24, 22/24, 1/2)
    mesh_stiffness : k̄ [N/m]
    helix_angle_deg : β [deg]
    """
    length = 0.4
    r1, r2 = 0.045, 0.120
    st = {"b1": length * 2 / 24, "b2": length * 22 / 24, "gear": length / 2}
    b = DriveTrainBuilder()
    axis = (0.0, 0.0, 1.0)
    b.add_shaft("pinion", STEEL, axis, (0.0, 0.0, 0.0), [(length, 0.05, 0.0)],
                stations=list(st.values()), elements_per_section=elements, shear=shear,
                rotary_inertia=rotary_inertia)
    b.add_shaft("wheel", STEEL, axis, (r1 + r2, 0.0, 0.0), [(length, 0.07, 0.0)],
                stations=list(st.values()), elements_per_section=elements, shear=shear,
                rotary_inertia=rotary_inertia)
    kb = bearing_matrix(radial=3e8, axial=1e8, tilt=1e4)
    for s in ("pinion", "wheel"):
        b.add_bearing(s, st["b1"], kb, name=f"{s}_1")
        b.add_bearing(s, st["b2"], kb, name=f"{s}_2")
    for s, m, r in (("pinion", 1.5, r1), ("wheel", 10.0, r2)):
        ip = 0.5 * m * r**2
        b.add_disk(s, st["gear"], m, ip, 0.5 * ip, name=f"{s}_gear")
    b.add_disk("pinion", 0.0, 5.0, 0.05, 0.025, name="motor")
    b.add_disk("wheel", length, 20.0, 0.5, 0.25, name="load")
    an = np.radians(20.0)
    beta = np.radians(helix_angle_deg)
    at = np.arctan(np.tan(an) / np.cos(beta))
    bb = np.arcsin(np.sin(beta) * np.cos(an))
    geo = cylindrical_mesh(b.position("pinion", st["gear"]), b.position("wheel", st["gear"]),
                           axis, axis, r1, r2, at, bb, 1, "drive",
                           "right" if helix_angle_deg else None)
    b.add_mesh(("pinion", st["gear"]), ("wheel", st["gear"]), geo.vector, mesh_stiffness,
               name="mesh")
    model = b.build()
    info = {"input": model.node_index("pinion", 0.0), "output": model.node_index("wheel", length),
            "mesh_geometry": [geo]}
    return model, info


def gear_chain(
    n_shafts: int = 10,
    elements_per_shaft: int = 80,
    mesh_stiffness: float = 1.2e9,
    helix_angle_deg: float = 15.0,
) -> tuple[DriveTrain, dict]:
    """Chain of ``n_shafts`` parallel steel shafts (along Z, L = 0.4 m, d = 50 mm), each on two
    bearings at 0.05 m and 0.35 m; shaft k's pinion (R = 40 mm, station 0.15 or 0.25 m
    alternately) meshes with shaft k+1's wheel (R = 80 mm, same station); centre lines turn by
    35° from one pair to the next. Gear bodies are disks; the first shaft carries an input
    inertia, the last an output inertia.

    DoFs: 6 (elements_per_shaft + 1) n_shafts (+ nodes added at component stations, none
    when ``elements_per_shaft`` is a multiple of 8).
    """
    length, rp, rw = 0.4, 0.04, 0.08
    an = np.radians(20.0)
    beta = np.radians(helix_angle_deg)
    at = np.arctan(np.tan(an) / np.cos(beta))
    bb = np.arcsin(np.sin(beta) * np.cos(an))
    axis = np.array([0.0, 0.0, 1.0])
    kb = bearing_matrix(radial=3e8, axial=1e8, tilt=1e4)
    b = DriveTrainBuilder()
    origin = np.zeros(3)
    mesh_station = [0.15 if k % 2 == 0 else 0.25 for k in range(n_shafts - 1)]
    names = [f"shaft{k}" for k in range(n_shafts)]
    for k, name in enumerate(names):
        b.add_shaft(name, STEEL, axis, origin, [(length, 0.05, 0.0)],
                    stations=[0.0, 0.05, 0.15, 0.25, 0.35, length],
                    elements_per_section=elements_per_shaft)
        b.add_bearing(name, 0.05, kb)
        b.add_bearing(name, 0.35, kb)
        if k < n_shafts - 1:
            ec = np.array([np.cos(np.radians(35.0 * k)), np.sin(np.radians(35.0 * k)), 0.0])
            origin = origin + (rp + rw) * unit(ec)
    for k in range(n_shafts - 1):
        s = mesh_station[k]
        b.add_disk(names[k], s, 0.8, 0.5 * 0.8 * rp**2, 0.25 * 0.8 * rp**2)
        b.add_disk(names[k + 1], s, 3.0, 0.5 * 3.0 * rw**2, 0.25 * 3.0 * rw**2)
        geo = cylindrical_mesh(b.position(names[k], s), b.position(names[k + 1], s), axis, axis,
                               rp, rw, at, bb, 1 if k % 2 == 0 else -1, "drive",
                               "right" if helix_angle_deg else None)
        b.add_mesh((names[k], s), (names[k + 1], s), geo.vector, mesh_stiffness,
                   name=f"mesh{k}")
    b.add_inertia(names[0], 0.0, 0.05)
    b.add_inertia(names[-1], length, 0.5)
    model = b.build()
    info = {"input": model.node_index(names[0], 0.0),
            "output": model.node_index(names[-1], length)}
    return model, info
