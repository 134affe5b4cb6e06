"""Benchmark: the modes stage's Campbell diagram on a two-shaft geared rotor with a 328-tooth
bull gear (benchmarks/studies/bull_gear.yaml, ≈ 560 DoFs, 50 Campbell speeds), against ROSS.

Usage::

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_campbell.py [--speeds 50] [--repeat 1]

Prints

1. the modes stage (``pipeline.stages.modes.compute_modes``, exactly as the workflow runs it,
   on the model and basis stages' results) with the default selection of tracked modes
   (``modal.track_energy_ratio``), with ``modal.track_modes: 16`` and the old rule (every mode
   up to 1.05 × the top line of the table, as ``modal.track_modes``): time, tracks,
   projected basis size;
2. accuracy, second method: the tracked frequencies and damping ratios at three speeds
   against the complete-basis projection (every elastic mode of the model, equal to the full
   state-space solution up to round-off);
3. when ``/work/venv-ross`` exists, ROSS 2.3.0 ``MultiRotor.run_campbell`` (16 frequencies,
   the same 50 speeds) on the same rotor built from ROSS elements (same shaft sections and
   element lengths, gears as rigid discs, same bearings and mesh stiffness), run in its own
   virtual environment by subprocess (ROSS is never a dependency of the project):

       python -m venv /work/venv-ross
       /work/venv-ross/bin/pip install ross-rotordynamics==2.3.0 "plotly<6"

Nothing is asserted; the tests never check times.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
STUDY = REPO / "benchmarks" / "studies" / "bull_gear.yaml"
ROSS_PYTHON = Path("/work/venv-ross/bin/python")


def ross_side(spec_path: str) -> None:
    """Run in ROSS's venv: build the rotor of ``spec_path`` (JSON) and time run_campbell."""
    import ross as rs  # noqa: PLC0415 (only in the ROSS venv)

    spec = json.loads(Path(spec_path).read_text())
    mat = rs.Material(name="steel", rho=spec["rho"], E=spec["E"], Poisson=spec["nu"])
    rotors = []
    for shaft in spec["shafts"]:
        elements = [rs.ShaftElement(L=le, idl=di, odl=do, material=mat, shear_effects=True,
                                    rotary_inertia=True, gyroscopic=True)
                    for le, do, di in shaft["elements"]]
        disks = [rs.GearElement(n=shaft["gear"]["node"], m=shaft["gear"]["m"],
                                Id=shaft["gear"]["Id"], Ip=shaft["gear"]["Ip"],
                                n_teeth=shaft["gear"]["teeth"],
                                pitch_diameter=shaft["gear"]["pitch"])]
        disks += [rs.DiskElement(n=d["node"], m=1e-3, Id=d["Ip"] / 2, Ip=d["Ip"])
                  for d in shaft["inertias"]]
        bearings = [rs.BearingElement(n=b["node"], kxx=b["k"], kyy=b["k"], cxx=b["c"],
                                      cyy=b["c"], kzz=b["kz"], czz=b["cz"])
                    for b in shaft["bearings"]]
        rotors.append(rs.Rotor(elements, disks, bearings))
    multi = rs.MultiRotor(rotors[0], rotors[1], coupled_nodes=tuple(spec["coupled"]),
                          gear_mesh_stiffness=spec["mesh_stiffness"])
    speeds = np.asarray(spec["speeds_rad_s"])
    start = time.perf_counter()
    camp = multi.run_campbell(speeds, frequencies=spec["frequencies"])
    seconds = time.perf_counter() - start
    wd = np.asarray(camp.wd) / (2 * np.pi)
    Path(spec_path + ".out").write_text(json.dumps(
        {"seconds": seconds, "ndof": int(multi.ndof), "frequencies_hz": wd.tolist()}))


def ross_spec(case, model_ds, speeds_rpm: np.ndarray, frequencies: int) -> dict:
    """The rotor of the study as ROSS elements (JSON-ready)."""
    cfg = case.config
    steel = cfg["materials"]["steel"]
    shafts = []
    for name in ("bull", "pinion"):
        sc = cfg["shafts"][name]
        edges = [0.0]
        for sec in sc["sections"]:
            n = int(np.ceil(sec["length"] / sc["max_element_length"] - 1e-9))
            edges += list(edges[-1] + sec["length"] * np.arange(1, n + 1) / n)
        edges = np.array(edges)
        stations = sorted({*(g["station"] for g in cfg["gears"].values() if g["shaft"] == name),
                           *(b["station"] for b in cfg["bearings"].values()
                             if b["shaft"] == name),
                           *(i["station"] for i in cfg["inertias"].values()
                             if i["shaft"] == name)})
        edges = np.unique(np.round(np.concatenate([edges, stations]), 12))
        elements = []
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            mid, at = 0.5 * (a + b), 0.0
            for sec in sc["sections"]:
                if mid < at + sec["length"]:
                    break
                at += sec["length"]
            elements.append((float(b - a), sec["outer_diameter"], sec.get("inner_diameter", 0.0)))

        def node(station, edges=edges):
            return int(np.argmin(np.abs(edges - station)))
        gear = next(g for g in cfg["gears"].values() if g["shaft"] == name)
        pitch = gear["module"] * gear["teeth"]
        mass = steel["density"] * np.pi / 4 * (pitch**2 - gear["bore_diameter"] ** 2) \
            * gear["face_width"]
        ip = mass / 8 * (pitch**2 + gear["bore_diameter"] ** 2)
        shafts.append({
            "elements": elements,
            "gear": {"node": node(gear["station"]), "m": mass, "Ip": ip,
                     "Id": ip / 2 + mass * gear["face_width"] ** 2 / 12,
                     "teeth": gear["teeth"], "pitch": pitch},
            "inertias": [{"node": node(i["station"]), "Ip": i["polar_inertia"]}
                         for i in cfg["inertias"].values() if i["shaft"] == name],
            "bearings": [{"node": node(b["station"]), "k": b["stiffness"]["radial"],
                          "c": b["damping"]["radial"], "kz": b["stiffness"].get("axial", 0.0),
                          "cz": b["damping"].get("axial", 0.0)}
                         for b in cfg["bearings"].values() if b["shaft"] == name]})
    mesh = next(iter(cfg["meshes"].values()))
    return {"rho": steel["density"], "E": steel["youngs_modulus"], "nu": steel["poisson_ratio"],
            "shafts": shafts, "coupled": [shafts[0]["gear"]["node"], shafts[1]["gear"]["node"]],
            "mesh_stiffness": mesh["excitation"]["mean_stiffness"],
            "speeds_rad_s": (speeds_rpm * np.pi / 30).tolist(), "frequencies": frequencies}


def stage_inputs():
    """The study's case, the model and basis stages' results and the modes slice."""
    from pipeline.config.load import load_yaml
    from pipeline.stages.basis import compute_basis
    from pipeline.stages.model import compute_model
    from pipeline.stages.ste import compute_ste
    from pipeline.stages.stiffness import compute_stiffness
    from pipeline.study.cases import prepare_study
    from pipeline.study.slices import basis_slice, modes_slice, ste_slice

    case = prepare_study(load_yaml(STUDY), STUDY.parent).case("base")
    label = case.torque_labels[0]
    stiffness = {m: compute_stiffness(compute_ste(ste_slice(case, m, label)))
                 for m in case.meshes}
    model = compute_model(case.config, stiffness, float(label), case.name)
    basis = compute_basis(basis_slice(case, label), model)
    return case, model, basis, modes_slice(case, label)


def reference(model_ds, basis_ds, diagram, speeds_idx):
    """Second method: complex modes on the complete basis at the chosen speed indices,
    matched to the tracks by MAC in modal coordinates; (max |Δf|/f, max |Δζ|/ζ)."""
    import importlib

    from pipeline.fem import assembly
    from pipeline.stages.basis import damped_drive_train, stored_modes
    cb = importlib.import_module("pipeline.modal.campbell")
    built = damped_drive_train(model_ds, basis_ds)
    matrices = assembly.assemble(built.model)
    full = stored_modes(basis_ds)
    reduced = cb.project(full, matrices)
    errs_f, errs_z = [], []
    for i in speeds_idx:
        lam, _, _ = cb.projected_modes(reduced, cb.shaft_speeds(diagram["ratios"],
                                                                diagram["speeds"][i]))
        for f, z in zip(diagram["f"][i], diagram["z"][i], strict=True):
            wn = 2 * np.pi * f / np.sqrt(1 - z**2)  # the track's λ = ωn (−ζ + i√(1 − ζ²))
            k = int(np.argmin(np.abs(lam - wn * (-z + 1j * np.sqrt(1 - z**2)))))
            ref_f = lam[k].imag / (2 * np.pi)
            ref_z = -lam[k].real / abs(lam[k])
            errs_f.append(abs(f / ref_f - 1))
            errs_z.append(abs(z / ref_z - 1))
    return max(errs_f), max(errs_z), full.n_modes


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--speeds", type=int, default=50, help="Campbell speeds")
    p.add_argument("--ross-side", default=None, help=argparse.SUPPRESS)
    p.add_argument("--skip-all", action="store_true",
                   help="skip the old rule (every mode up to the top line: minutes)")
    args = p.parse_args(argv)
    if args.ross_side:
        ross_side(args.ross_side)
        return 0
    from pipeline.stages.modes import compute_modes

    case, model, basis, piece = stage_inputs()
    top = max(b["stop"] for b in case.config["operating"]["speeds_rpm"])
    speeds = np.linspace(0.0, 1.2 * top, args.speeds)
    piece["modal"]["campbell_speeds_rpm"] = speeds.tolist()
    print(f"rotor: {model.sizes['dof']} DoFs, {basis.sizes['mode']} basis modes up to "
          f"{float(basis['natural_frequency'].max()):.0f} Hz; {args.speeds} Campbell speeds "
          f"0–{speeds[-1]:.0f} rpm")
    runs = [("default (track_energy_ratio 0.01)", {}), ("track_modes: 16", {"track_modes": 16})]
    if not args.skip_all:
        runs.append(("rule before #13 (modes ≤ 1.05 × top line)", {"track_modes": 10**6}))
    ours = {}
    for label, extra in runs:
        sub = dict(piece, modal={**piece["modal"], **extra})
        if "track_modes" in extra and extra["track_modes"] > 1000:
            # the rule before #13: every mode below 1.05 × the top line of the table
            line = 1.05 * sub["modal"]["harmonics"] * top * 328 / 60.0
            sub["modal"]["track_modes"] = int(np.sum(basis["natural_frequency"].values <= line))
        start = time.perf_counter()
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            ds = compute_modes(sub, model, basis)
        seconds = time.perf_counter() - start
        f = ds["natural_frequency"].values
        ours[label] = seconds
        print(f"ours, {label:42s} {seconds:8.2f} s  {ds.sizes['track']:4d} tracks up to "
              f"{np.nanmax(f):7.0f} Hz on {ds.attrs['campbell_basis_modes']} basis modes, "
              f"{ds.sizes['critical']} crossings"
              + (f"  WARNING {caught[0].message}" if caught else ""))
        if label.startswith(("default", "track_modes")):
            diagram = {"f": f, "z": ds["damping_ratio"].values, "speeds": speeds,
                       "ratios": dict(zip(model["shaft"].values.tolist(),
                                          model["shaft_speed_ratio"].values.tolist(),
                                          strict=True))}
            ef, ez, n_full = reference(model, basis, diagram, [0, args.speeds // 2,
                                                               args.speeds - 1])
            print(f"      accuracy vs the complete basis ({n_full} modes) at 3 speeds: "
                  f"max |Δf|/f = {ef:.1e}, max |Δζ|/ζ = {ez:.1e}")
    if ROSS_PYTHON.exists():
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / "rotor.json"
            path.write_text(json.dumps(ross_spec(case, model, speeds, 16)))
            subprocess.run([str(ROSS_PYTHON), __file__, "--ross-side", str(path)],
                           capture_output=True, text=True, check=True,
                           env={"OPENBLAS_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"})
            res = json.loads(Path(str(path) + ".out").read_text())
        wd = np.asarray(res["frequencies_hz"])
        print(f"ROSS run_campbell (16 frequencies, {res['ndof']} DoFs) {res['seconds']:8.2f} s; "
              f"at 0 rpm its lowest frequencies {np.round(wd[0, :6]).tolist()} Hz")
        first = next(iter(ours.values()))
        print(f"speed-up of the default selection over ROSS: {res['seconds'] / first:.1f}×; "
              f"track_modes 16: {res['seconds'] / ours['track_modes: 16']:.1f}×")
    else:
        print(f"ROSS: {ROSS_PYTHON} not found (see the module docstring)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
