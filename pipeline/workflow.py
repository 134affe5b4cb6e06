"""Helpers of the Snakemake workflow: study loading, result paths, rule parameters.

The ``Snakefile`` and ``rules/*.smk`` hold no logic: every value they need comes from one
function here, so that the path pattern and the config slices live in one tested place.

The result paths and log paths (:data:`PATTERNS`, :func:`log_pattern`) live in
:mod:`pipeline.paths` and are re-exported here for the rules (``wf.PATTERNS``).
"""

from __future__ import annotations

import shlex
import sys
from pathlib import Path

from pipeline import resources as resources  # re-exported for the rules (wf.resources)
from pipeline.canonical import canonical_json, config_hash
from pipeline.config.errors import ConfigError
from pipeline.config.load import DEFAULT_CONFIG_PATH, deep_merge, load_yaml
from pipeline.paths import PATTERNS as PATTERNS  # re-exported for the rules
from pipeline.paths import log_pattern as log_pattern
from pipeline.provenance import code_fingerprint
from pipeline.study.cases import Case, Study, prepare_study
from pipeline.study.slices import (
    basis_slice,
    findings_slice,
    model_slice,
    modes_slice,
    response_slice,
    spectra_slice,
    ste_slice,
    stiffness_slice,
    table_file,
)


def interpreter(conda: bool, workflow_dir: str | Path) -> str:
    """Start of every rule's shell command: the Python that runs ``python -m pipeline.stages.*``.

    * Installed environment (no ``--software-deployment-method conda``): the interpreter that
      runs Snakemake, by its full path, so that ``/path/to/venv/bin/python -m snakemake`` from a
      venv that is not activated still runs the jobs in that venv (a bare ``python`` would be
      whatever comes first on ``PATH``).
    * Under ``--software-deployment-method conda``: a bare ``python``, the one of the rule's
      activated environment (``envs/pipeline.yaml``). That environment holds the dependencies,
      not the pipeline package, so ``PYTHONPATH`` is set to the workflow's folder (the folder of
      the Snakefile, which holds ``pipeline/``): the jobs import the same ``pipeline`` code that
      the Snakefile imported and fingerprinted (Snakemake puts that folder first on
      ``sys.path``), and nothing of the calling environment's ``PYTHONPATH``.

    The text is a Snakemake shell template: braces in the paths are doubled.
    """
    if conda:
        command = f"PYTHONPATH={shlex.quote(str(workflow_dir))} python"
    else:
        command = shlex.quote(sys.executable)
    return command.replace("{", "{{").replace("}", "}}")


#: Wildcard constraints shared by every rule.
WILDCARDS = {
    "case": r"[A-Za-z][A-Za-z0-9_\-]*",
    "mesh": r"[A-Za-z][A-Za-z0-9_\-]*",
    "block": r"[A-Za-z][A-Za-z0-9_\-]*",
    "torque": r"[0-9]+(\.[0-9]+)?",
}


def torque_value(study: Study, wildcards) -> float:
    """The input torque [N·m] of a job's ``{torque}`` label."""
    return _case(study, wildcards).torque(wildcards.torque)


def study_dir(configfiles: list, basedir: str | Path) -> Path:
    """Folder of the study file given with ``--configfile`` (the last one), or ``config/``."""
    if configfiles:
        return Path(configfiles[-1]).resolve().parent
    return Path(basedir).resolve() / "config"


def use_default_study(config: dict, configfiles: list) -> None:
    """Without ``--configfile``, run the default study (``--config`` values still override).

    ``config`` is Snakemake's global config dict; it is completed in place.
    """
    if configfiles:
        return
    merged = deep_merge(load_yaml(DEFAULT_CONFIG_PATH), config)
    config.clear()
    config.update(merged)


def load_study(config: dict, base_dir: str | Path) -> Study:
    """Validate the study; on a :class:`~pipeline.config.errors.ConfigError` print it and stop.

    Nothing is computed and no file is written before this returns.
    """
    try:
        return prepare_study(config, base_dir)
    except ConfigError as exc:
        print(f"\nStudy configuration error: {exc}\n", file=sys.stderr)
        raise SystemExit(1) from None


def all_targets(study: Study) -> list[str]:
    """Every final result of the study (what ``rule all`` asks for)."""
    targets = []
    for case in study.cases.values():
        for torque in case.torque_labels:
            for mesh in case.meshes:
                targets.append(PATTERNS["stiffness"].format(case=case.name, mesh=mesh,
                                                            torque=torque))
            targets.append(PATTERNS["model"].format(case=case.name, torque=torque))
            targets.append(PATTERNS["modes"].format(case=case.name, torque=torque))
            targets += [PATTERNS["spectra"].format(case=case.name, torque=torque,
                                                   block=block.name)
                        for block in case.speed_blocks]  # the same job writes the export
        targets.append(PATTERNS["model_figure"].format(case=case.name))
        targets += [PATTERNS["ste_figure"].format(case=case.name, mesh=mesh)
                    for mesh in case.meshes]
    targets += [PATTERNS["report"], PATTERNS["findings"]]
    return targets


def report_inputs(study: Study) -> list[str]:
    """Every file the report reads: figures, modes, spectra and the response files that hold
    the spectra's lines (:mod:`pipeline.signal.spectra_file`) of every case, the ste and
    stiffness files of every mesh and torque (the gear and mesh summary), and the
    findings."""
    files = []
    for case in study.cases.values():
        files.append(PATTERNS["model_figure"].format(case=case.name))
        files += [PATTERNS["ste_figure"].format(case=case.name, mesh=m) for m in case.meshes]
        files.append(PATTERNS["modes_figure"].format(case=case.name,
                                                     torque=case.torque_labels[-1]))
        for torque in case.torque_labels:
            files.append(PATTERNS["modes"].format(case=case.name, torque=torque))
            files += [PATTERNS[kind].format(case=case.name, mesh=m, torque=torque)
                      for m in case.meshes for kind in ("ste", "stiffness")]
            for b in case.speed_blocks:
                files += [PATTERNS[kind].format(case=case.name, torque=torque, block=b.name)
                          for kind in ("spectra", "response")]
    files.append(PATTERNS["findings"])
    return files


def findings_inputs(study: Study) -> list[str]:
    """Every file the findings stage reads: per case and torque the model, basis and modes
    files (the rerun of a finding's speed, the mode labels and critical speeds) and per block
    the spectra and response files."""
    files = []
    for case in study.cases.values():
        for torque in case.torque_labels:
            files += [PATTERNS[kind].format(case=case.name, torque=torque)
                      for kind in ("model", "basis", "modes")]
            for b in case.speed_blocks:
                files += [PATTERNS[kind].format(case=case.name, torque=torque, block=b.name)
                          for kind in ("spectra", "response")]
    return files


def findings_json(study: Study) -> str:
    """Canonical JSON of the findings stage's slice (:func:`findings_slice`)."""
    return canonical_json(findings_slice(study.cases.values()))


def report_study(study: Study) -> str:
    """JSON summary of the study the report stage reads (cases, their settings and hashes)."""
    keys = ("shafts", "gears", "bearings", "meshes", "operating", "solver", "damping", "modal",
            "report")
    cases = []
    for case in sorted(study.cases.values(), key=lambda c: c.name):  # canonical: by name
        cases.append({"name": case.name, "torques": case.torque_labels,
                      "hash": config_hash(case.config),
                      "config": {k: case.config[k] for k in keys}})
    first = next(iter(study.cases.values())).config["study"]
    return canonical_json({"name": first["name"],
                               "description": first["description"], "cases": cases})


def _case(study: Study, wildcards) -> Case:
    try:
        return study.case(wildcards.case)
    except KeyError:
        raise ValueError(f"unknown case {wildcards.case!r}; the study has "
                         f"{sorted(study.cases)}") from None


def slice_json(stage: str, study: Study, wildcards) -> str:
    """Canonical JSON of the config slice the job of ``stage`` reads."""
    case = _case(study, wildcards)
    if stage == "model":
        return canonical_json(model_slice(case, wildcards.torque))
    if stage == "basis":
        return canonical_json(basis_slice(case, wildcards.torque))
    if stage == "modes":
        return canonical_json(modes_slice(case, wildcards.torque))
    if stage == "response":
        return canonical_json(response_slice(case, wildcards.torque, wildcards.block))
    if stage == "spectra":
        return canonical_json(spectra_slice(case, wildcards.torque, wildcards.block))
    makers = {"ste": ste_slice, "stiffness": stiffness_slice}
    return canonical_json(makers[stage](case, wildcards.mesh, wildcards.torque))


def stiffness_inputs(study: Study, wildcards) -> dict[str, str]:
    """The stiffness files of every mesh of a case at a torque (model stage inputs)."""
    case = _case(study, wildcards)
    return {mesh: PATTERNS["stiffness"].format(case=case.name, mesh=mesh,
                                               torque=wildcards.torque) for mesh in case.meshes}


def stiffness_arguments(files) -> str:
    """``MESH=FILE ...`` arguments of the model command line from its named inputs."""
    return " ".join(shlex.quote(f"{name}={path}") for name, path in files.items())


def ste_figure_inputs(study: Study, wildcards) -> dict[str, list[str]]:
    """The ste and stiffness files of one mesh of a case at every torque (STE figure)."""
    case = _case(study, wildcards)
    return {stage: [PATTERNS[stage].format(case=case.name, mesh=wildcards.mesh, torque=t)
                    for t in case.torque_labels] for stage in ("stiffness", "ste")}


def figure_model_input(study: Study, wildcards) -> str:
    """The model file the drive-train figure of a case is drawn from (its first torque)."""
    case = _case(study, wildcards)
    return PATTERNS["model"].format(case=case.name, torque=case.torque_labels[0])


def table_input(study: Study, wildcards) -> list[str]:
    """The STE table file a ``ste`` job reads (empty unless method ``table``)."""
    return table_file(_case(study, wildcards), wildcards.mesh)


def table_argument(table_files) -> str:
    """``--table FILE`` for the ste command line, or nothing."""
    files = [str(f) for f in table_files] if not isinstance(table_files, str) else [table_files]
    files = [f for f in files if f]
    return f"--table {shlex.quote(files[0])}" if files else ""


def code(stage: str, study: Study | None = None, wildcards=None) -> str:
    """Fingerprint of the code a job of ``stage`` runs (see :mod:`pipeline.provenance`).

    For the ``ste`` stage it depends on the mesh's excitation method (``study`` and
    ``wildcards`` needed).
    """
    if stage == "ste":
        method = _case(study, wildcards).config["meshes"][wildcards.mesh]["excitation"]["method"]
        return code_fingerprint(f"ste:{method}")
    return code_fingerprint(stage)
