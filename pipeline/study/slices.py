"""Config slices: exactly what each stage reads of a case, as canonical JSON.

Each stage job gets its slice on the command line and in its result file's provenance; the
workflow fingerprints it, so Snakemake reruns exactly the jobs whose inputs changed
(docs/architecture.md §3). A slice holds a stage's own keys only: what earlier stages wrote
comes from their files.
"""

from __future__ import annotations

import copy
import hashlib
import math
from collections.abc import Mapping
from pathlib import Path

from pipeline.config.load import resolve_path
from pipeline.study.cases import Case
from pipeline.study.layout import (
    bevel_shaft_angle,
    helix_sense,
    mesh_is_bevel,
    mesh_lead_terms,
    mesh_torque_ratios,
)
from pipeline.study.speeds import speed_block

# --------------------------------------------------------------------------------------------


def ste_slice(case: Case, mesh: str, torque_label: str) -> dict:
    """Config slice of the ``ste`` stage for one mesh at one input torque.

    It holds exactly what the stage reads: the mesh, its two gears and their materials, the
    driver torque derived from the input torque (so an edit elsewhere in the train reruns the
    job only if it changes that torque), and the ``ste`` settings. Table files enter by their
    content hash.
    """
    cfg = case.config
    # what the ste stage reads of the mesh: its gears, excitation and element slice count
    # (clocking, damping, flank and the element's misalignment belong to later stages)
    mesh_cfg = {k: copy.deepcopy(v) for k, v in cfg["meshes"][mesh].items()
                if k in ("driver", "driven", "excitation", "slices")}
    gears = {role: copy.deepcopy(cfg["gears"][mesh_cfg[role]]) for role in ("driver", "driven")}
    materials = {role: copy.deepcopy(cfg["materials"][gears[role]["material"]])
                 for role in ("driver", "driven")}
    torque = case.torque(torque_label)
    ratio = mesh_torque_ratios(cfg, case=case.name)[mesh]
    piece = {
        "mesh": mesh,
        "mesh_config": mesh_cfg,
        "gears": gears,
        "materials": materials,
        "input_torque": torque,
        "driver_torque": torque * ratio,
        "ste_settings": copy.deepcopy(cfg["ste"]),
    }
    if mesh_cfg["excitation"]["method"] == "analytic" and not mesh_is_bevel(cfg, mesh_cfg):
        piece["helix_sense"] = helix_sense(cfg, mesh_cfg, case.name)
    if mesh_is_bevel(cfg, mesh_cfg):
        piece["shaft_angle_deg"] = math.degrees(
            bevel_shaft_angle(cfg, gears["driver"], gears["driven"])
        )
    if mesh_cfg["excitation"]["method"] == "table":
        path = resolve_path(mesh_cfg["excitation"]["file"], case.base_dir)
        piece["table_sha256"] = hashlib.sha256(path.read_bytes()).hexdigest()
    return piece


def stiffness_slice(case: Case, mesh: str, torque_label: str) -> dict:
    """Config slice of the ``stiffness`` stage: the same as the ``ste`` stage reads."""
    return ste_slice(case, mesh, torque_label)


#: Keys of a case the ``model`` stage reads (meshes without their excitation: the mean
#: stiffness comes from the stiffness stage's files; of ``damping`` only the mesh ratio, the
#: group damping is the basis stage's, :data:`BASIS_DAMPING_KEYS`).
MODEL_KEYS = ("materials", "shafts", "gears", "disks", "bearings", "couplings", "inertias")

#: ``damping`` keys of the ``basis`` stage (group damping of the whole train)
BASIS_DAMPING_KEYS = ("modal_ratio", "rayleigh_stiffness", "rayleigh_mass")


#: the band's top speed is the sweep's top speed rounded up to a multiple of this [rpm]:
#: refining or extending a sweep within it reruns no basis stage (and so no existing response)
DAMPING_BAND_STEP_RPM = 1000.0


def damping_band(config: Mapping) -> dict:
    """What the basis stage needs to place its band (modes and modal-ratio fit)
    (:func:`pipeline.modal.eigen.band_top`): the top input speed of the sweep rounded up to a
    multiple of :data:`DAMPING_BAND_STEP_RPM` [rpm] (the fit is a property of the structure;
    the band only has to cover the sweep's mesh lines, with margin), the response's mesh
    harmonics and ``modal.max_frequency`` (None when not given)."""
    top = max(max(speed_block(b).speeds_rpm) for b in config["operating"]["speeds_rpm"])
    top = DAMPING_BAND_STEP_RPM * math.ceil(top / DAMPING_BAND_STEP_RPM)
    return {"top_speed_rpm": float(top), "harmonics": int(config["solver"]["harmonics"]),
            "max_frequency": config["modal"].get("max_frequency")}


def model_slice(case: Case, torque_label: str) -> dict:
    """Config slice of the ``model`` stage for one case at one input torque (a mesh with
    ``slices`` ≥ 2 carries its lead terms as ``lead``, :func:`mesh_lead_terms`)."""
    config = case.config
    piece = {key: copy.deepcopy(config[key]) for key in MODEL_KEYS}
    piece["damping"] = {k: v for k, v in config["damping"].items()
                        if k not in BASIS_DAMPING_KEYS}
    piece["meshes"] = {name: {k: v for k, v in mesh.items()
                              if k not in ("excitation", "clocking_deg")}
                       for name, mesh in config["meshes"].items()}
    for name, mesh in config["meshes"].items():
        if mesh["slices"] > 1:
            piece["meshes"][name]["lead"] = mesh_lead_terms(mesh)
    operating = config["operating"]
    piece["operating"] = {k: copy.deepcopy(operating[k]) for k in ("input", "output", "rotation")
                          if k in operating}
    return {"case": case.name, "input_torque": case.torque(torque_label), "case_config": piece}


def basis_slice(case: Case, torque_label: str) -> dict:
    """Config slice of the ``basis`` stage: the group damping keys (``damping.modal_ratio``,
    ``damping.rayleigh_stiffness``), the band (:func:`damping_band`) and ``modal.num_modes``;
    the model comes from the model file."""
    damping = case.config["damping"]
    return {"case": case.name, "torque": torque_label,
            "damping": {k: damping[k] for k in BASIS_DAMPING_KEYS},
            "band": damping_band(case.config),
            "num_modes": case.config["modal"].get("num_modes")}


def modes_slice(case: Case, torque_label: str) -> dict:
    """Config slice of the ``modes`` stage: the modal settings, the sweep's lowest and highest
    input speed [rpm] (the default frequency limit, the Campbell range and the critical-speed
    window: a speed block added or refined inside the sweep reruns nothing here) and the
    number of mesh harmonics of the response; the model comes from the model file alone, so
    an edit of the train reruns this stage only through a changed model file."""
    speeds = [v for b in case.speed_blocks for v in b.speeds_rpm]
    return {"case": case.name, "torque": torque_label,
            "modal": copy.deepcopy(case.config["modal"]),
            "sweep_rpm": [float(min(speeds)), float(max(speeds))],
            "harmonics": case.config["solver"]["harmonics"]}


def response_slice(case: Case, torque_label: str, block: str) -> dict:
    """Config slice of the ``response`` stage: one speed block, the solver and modal
    settings and the mesh clocking angles (``meshes.<name>.clocking_deg``, which change no
    matrix); the model comes from the model file alone."""
    blocks = {b["name"]: b for b in case.config["operating"]["speeds_rpm"]}
    return {"case": case.name, "torque": torque_label,
            "block": copy.deepcopy(blocks[block]),
            "solver": copy.deepcopy(case.config["solver"]),
            "modal": {k: v for k, v in case.config["modal"].items() if k == "max_frequency"},
            "clocking_deg": {name: float(mesh["clocking_deg"])
                             for name, mesh in case.config["meshes"].items()
                             if mesh["clocking_deg"]}}


def spectra_slice(case: Case, torque_label: str, block: str) -> dict:
    """Config slice of the ``spectra`` stage: its settings and those of the export the same
    job writes (``export.speeds_rpm``); the response file carries the rest."""
    return {"case": case.name, "torque": torque_label, "block": block,
            "spectra": copy.deepcopy(case.config["spectra"]),
            "export": copy.deepcopy(case.config["export"])}


def findings_slice(cases) -> dict:
    """Config slice of the ``findings`` stage of a study's ``cases`` (:class:`Case`, any
    order): ``report.findings`` and ``report.noise_floor`` (of the first case by name: the
    study's report keys), and the cases, torque labels and speed blocks whose files it reads;
    every other key reaches it through the result files (the response slice of a block is in
    its response file's provenance), so another ``report`` key reruns the report alone."""
    ordered = sorted(cases, key=lambda c: c.name)
    report = ordered[0].config["report"]
    return {"findings": int(report["findings"]), "noise_floor": float(report["noise_floor"]),
            "cases": [{"name": c.name, "torques": list(c.torque_labels),
                       "blocks": [b.name for b in c.speed_blocks]} for c in ordered]}


def table_file(case: Case, mesh: str) -> list[str]:
    """The STE table file of a mesh (as a one-element list), or ``[]`` for other methods."""
    excitation = case.config["meshes"][mesh]["excitation"]
    if excitation["method"] != "table":
        return []
    path = resolve_path(excitation["file"], case.base_dir)
    try:  # relative to the working folder when inside it, so a copied run folder stays valid
        return [str(path.relative_to(Path.cwd().resolve()))]
    except ValueError:
        return [str(path)]
