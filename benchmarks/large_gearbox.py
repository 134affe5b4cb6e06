"""Generator of large synthetic gearboxes: a long multi-stage series train of parallel shafts.

    python benchmarks/large_gearbox.py --stages 8 --output examples/large/study.yaml

The train (housing frame: every shaft axis along X, shaft centres in the YZ plane):

- ``stages`` cylindrical meshes in series on ``stages + 1`` geared shafts ``s00 … sNN``
  placed in a zig-zag (each centre at the operating centre distance a_w = (r_b1 + r_b2)/cos α_wt
  of its mesh from the previous one, ISO 21771, :func:`pipeline.gears.geometry.
  operating_centre_distance`, alternately ±30° from the Y axis so that no two shafts
  overlap); every intermediate shaft carries one driven and one driving gear. The pipeline
  refuses torque splits and loops (``pipeline.study.layout.shaft_torques``), hence a series
  train and not a split-torque one.
- Even stages are spur pairs, odd stages helical (β = 15°, opposite hands).
- Tooth counts cycle so that the mesh frequencies alternate fe₀ and 2/3 fe₀ (the shaft
  types A = (driven 36, driver 24) and B = (driven 30, driver 45): fe_{i+1}/fe_i =
  z_driver/z_driven of the shaft between them). Commensurate frequencies keep the number of
  physical lines of the response small (lines at k·fe₀/3, k ≤ Σ_m 3 or 2).
- Two extra shafts on couplings (6×6 springs, torsion included): the engine drive shaft
  ``engine_shaft`` ahead of ``s00`` and the rotor drive shaft ``rotor_shaft`` after the last
  geared shaft, each with its external inertia; they carry no mean torque (the torque enters
  and leaves at the geared shafts' ends).
- Every shaft on two bearings (the first one also axial), every shaft cut into
  ``elements_per_shaft`` elements (``max_element_length``), 6 DoF per node.
- Synthetic excitation (``k = k̄(1 + 0.1 sin(z₁θ₁))``, k̄ = 20 N/(mm·µm) × face width,
  ISO 6336-1 method C order), one torque, one speed block of ``speeds`` speeds, solver
  harmonics N (default 1: the box lattice of the harmonic balance has (2N + 1)^stages points,
  docs/solvers.md §2.1, so N = 1 is the only affordable choice for 8 or more meshes) and the
  spectral iteration (``solver.method: spectral_iteration``, docs/solvers.md §5) by default:
  it needs no factorisation of the reduced lattice system, whose sparse LU (the
  harmonic_balance method) takes minutes and gigabytes per speed at 8 meshes (3^8 × 8 =
  52,488 unknowns coupled along 8 lattice axes; ``benchmarks/bench_large.py``).

The function is pure; the CLI writes the study as YAML.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import yaml

from pipeline.gears.geometry import operating_centre_distance

#: shaft length [m], sections (journal, body, journal) as (length, outer, inner) [m]
SHAFT_LENGTH = 0.30
SECTIONS = ((0.06, 0.045, 0.020), (0.18, 0.055, 0.025), (0.06, 0.045, 0.020))
#: stations of the even and odd stages' gear pairs, of the two bearings [m]
MESH_STATIONS = (0.10, 0.20)
BEARING_STATIONS = (0.03, 0.27)
#: normal module [m], face width [m], normal pressure angle [deg], helix angle [deg]
MODULE = 0.003
FACE_WIDTH = 0.030
PRESSURE_ANGLE_DEG = 20.0
HELIX_ANGLE_DEG = 15.0
#: mesh stiffness per unit face width, N/m per m (20 N/(mm·µm), ISO 6336-1 c_γ order)
STIFFNESS_PER_WIDTH = 2.0e10
#: (driven, driver) teeth of the intermediate shaft types A and B, teeth of the first driver
SHAFT_TYPES = ((36, 24), (30, 45))
FIRST_DRIVER_TEETH = 24
#: zig-zag angle of the line of centres from the Y axis [deg]
ZIGZAG_DEG = 30.0
#: coupled engine and rotor shafts: length [m], outer and inner diameter [m]
COUPLED_SHAFT = (0.20, 0.040, 0.025)


def _steel() -> dict:
    return {"youngs_modulus": 2.06e11, "poisson_ratio": 0.3, "density": 7850.0}


def _shaft(origin: list[float], elements: int, length: float = SHAFT_LENGTH,
           sections=SECTIONS) -> dict:
    return {"material": "steel", "axis": [1.0, 0.0, 0.0], "origin": origin,
            "sections": [{"length": a, "outer_diameter": d, "inner_diameter": b}
                         for a, d, b in sections],
            "max_element_length": length / elements}


def _gear(shaft: str, station: float, teeth: int, helical: bool, hand: str) -> dict:
    gear = {"shaft": shaft, "station": station, "kind": "helical" if helical else "spur",
            "teeth": teeth, "module": MODULE, "face_width": FACE_WIDTH,
            "pressure_angle_deg": PRESSURE_ANGLE_DEG, "bore_diameter": 0.05,
            "material": "steel"}
    if helical:
        gear["helix_angle_deg"] = HELIX_ANGLE_DEG
        gear["hand"] = hand
    return gear


def _bearing(shaft: str, station: float, axial: bool) -> dict:
    stiffness = {"radial": 3.0e8, "tilt": 1.0e4}
    damping = {"radial": 1.0e3}
    if axial:
        stiffness["axial"] = 2.0e8
        damping["axial"] = 5.0e2
    return {"shaft": shaft, "station": station, "stiffness": stiffness, "damping": damping}


def stage_teeth(stages: int) -> list[tuple[int, int]]:
    """(driver, driven) teeth of every stage: the first driver, then the intermediate shafts
    alternately of type A and B (:data:`SHAFT_TYPES`)."""
    teeth, driver = [], FIRST_DRIVER_TEETH
    for i in range(stages):
        driven, next_driver = SHAFT_TYPES[i % 2]
        teeth.append((driver, driven))
        driver = next_driver
    return teeth


def large_gearbox(stages: int = 8, elements_per_shaft: int = 90, speeds: int = 200,
                  torque: float = 400.0, speed_range_rpm: tuple[float, float] = (1000.0, 4000.0),
                  harmonics: int = 1, coupled_shafts: bool = True,
                  method: str = "spectral_iteration") -> dict:
    """The study mapping of a ``stages``-stage series train (module docstring).

    Parameters
    ----------
    stages : meshes in series (≥ 1); stages + 1 geared shafts (+ 2 coupled shafts)
    elements_per_shaft : elements of each geared shaft (max_element_length = 0.3 m / it)
    speeds : input speeds of the one speed block ``sweep`` over ``speed_range_rpm`` [rpm]
    torque : the one input torque [N·m]
    harmonics : solver.harmonics N
    method : solver.method (harmonic_balance, spectral_iteration or newmark)
    coupled_shafts : add the engine and rotor drive shafts on couplings
    """
    if stages < 1 or elements_per_shaft < 3 or speeds < 1:
        raise ValueError(f"need stages ≥ 1, elements_per_shaft ≥ 3 and speeds ≥ 1, got "
                         f"{stages}, {elements_per_shaft}, {speeds}")
    alpha, beta = math.radians(PRESSURE_ANGLE_DEG), math.radians(HELIX_ANGLE_DEG)
    shafts, gears, meshes, bearings = {}, {}, {}, {}
    names = [f"s{i:02d}" for i in range(stages + 1)]
    centre = [0.0, 0.0]
    for i, name in enumerate(names):
        shafts[name] = _shaft([0.0, centre[0], centre[1]], elements_per_shaft)
        for j, station in enumerate(BEARING_STATIONS):
            bearings[f"B{i:02d}{'ab'[j]}"] = _bearing(name, station, axial=j == 0)
        if i == stages:
            break
        z1, z2 = stage_teeth(stages)[i]
        helical = i % 2 == 1
        station = MESH_STATIONS[i % 2]
        gears[f"g{i:02d}_driver"] = _gear(name, station, z1, helical, "right")
        gears[f"g{i:02d}_driven"] = _gear(names[i + 1], station, z2, helical, "left")
        meshes[f"m{i:02d}"] = {
            "driver": f"g{i:02d}_driver", "driven": f"g{i:02d}_driven",
            "excitation": {"method": "synthetic",
                           "mean_stiffness": STIFFNESS_PER_WIDTH * FACE_WIDTH,
                           "harmonics": [{"order": 1, "amplitude": 0.1}]}}
        distance = operating_centre_distance(z1, z2, MODULE, 0.0, 0.0, alpha,
                                             beta if helical else 0.0)
        angle = math.radians(ZIGZAG_DEG if i % 2 == 0 else -ZIGZAG_DEG)
        centre = [centre[0] + distance * math.cos(angle), centre[1] + distance * math.sin(angle)]
    inertias = {"engine": {"shaft": names[0], "station": 0.0, "polar_inertia": 0.05},
                "load": {"shaft": names[-1], "station": SHAFT_LENGTH, "polar_inertia": 0.5}}
    couplings = {}
    if coupled_shafts:
        length, outer, inner = COUPLED_SHAFT
        ends = {"engine_shaft": (names[0], -length, 0.0, length),
                "rotor_shaft": (names[-1], SHAFT_LENGTH, SHAFT_LENGTH, 0.0)}
        for extra, (geared, x0, geared_station, coupled_station) in ends.items():
            origin = list(shafts[geared]["origin"])
            origin[0] = x0
            shafts[extra] = _shaft(origin, max(3, elements_per_shaft // 2), length,
                                   ((length, outer, inner),))
            for j, station in enumerate((0.15 * length, 0.85 * length)):
                bearings[f"B_{extra}_{'ab'[j]}"] = _bearing(extra, station, axial=j == 0)
            couplings[f"C_{extra}"] = {
                "shaft": extra, "station": coupled_station,
                "to": {"shaft": geared, "station": geared_station},
                "stiffness": {"radial": 1.0e8, "axial": 1.0e8, "tilt": 1.0e5,
                              "torsion": 2.0e5}}
        inertias["engine"]["shaft"], inertias["engine"]["station"] = "engine_shaft", 0.0
        inertias["load"]["shaft"], inertias["load"]["station"] = "rotor_shaft", length
    low, high = speed_range_rpm
    return {
        "study": {"name": f"large-series-train-{stages}",
                  "description": (f"Synthetic {stages}-stage series train of parallel shafts "
                                  f"(benchmarks/large_gearbox.py --stages {stages} "
                                  f"--elements-per-shaft {elements_per_shaft} --speeds "
                                  f"{speeds})")},
        "materials": {"steel": _steel()},
        "shafts": shafts, "gears": gears, "meshes": meshes, "bearings": bearings,
        "couplings": couplings, "inertias": inertias,
        "operating": {"input": {"shaft": names[0], "station": 0.0},
                      "output": {"shaft": names[-1], "station": SHAFT_LENGTH},
                      "rotation": "positive", "torques": [float(torque)],
                      "speeds_rpm": [{"name": "sweep", "start": float(low), "stop": float(high),
                                      "num": int(speeds)}]},
        "ste": {"points_per_period": 32},
        "damping": {"modal_ratio": 0.02, "mesh_ratio": 0.05},
        "solver": {"method": method, "harmonics": int(harmonics)},
        "report": {"bearings": [f"B{i:02d}a" for i in (0, stages)], "harmonics": 1},
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stages", type=int, default=8)
    parser.add_argument("--elements-per-shaft", type=int, default=90)
    parser.add_argument("--speeds", type=int, default=200)
    parser.add_argument("--torque", type=float, default=400.0)
    parser.add_argument("--harmonics", type=int, default=1)
    parser.add_argument("--method", default="spectral_iteration",
                        choices=("harmonic_balance", "spectral_iteration", "newmark"))
    parser.add_argument("--output", type=Path, required=True)
    args = parser.parse_args(argv)
    study = large_gearbox(args.stages, args.elements_per_shaft, args.speeds, args.torque,
                          harmonics=args.harmonics, method=args.method)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(f"# {study['study']['description']}\n"
                           + yaml.safe_dump(study, sort_keys=False), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
