"""Helpers of the Snakemake workflow: study loading, result paths, rule parameters.

The ``Snakefile`` and ``rules/*.smk`` hold no logic: every value they need comes from one
function here, so that the path pattern and the config slices live in one tested place.

The result paths and log paths (:data:`PATTERNS`, :func:`log_pattern`) live in
:mod:`pipeline.paths` and are re-exported here for the rules (``wf.PATTERNS``).
"""

from __future__ import annotations

import hashlib
import json
import shlex
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass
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


#: The ``--config`` key that runs the default study outside the workflow's folder.
DEFAULT_STUDY_KEY = "default_study"


def study_config(configfiles: list, overrides: Mapping, workdir: str | Path,
                 basedir: str | Path) -> dict:
    """The study to run, read strictly (:mod:`pipeline.config.yaml_text`).

    * With ``--configfile`` (``configfiles``): those files, each read again strictly and
      deep-merged in order (as Snakemake merges them, whose own reading keeps the last of a
      duplicate key and reads ``no`` as False), then the ``--config`` values (``overrides``).
    * Without: the default study (``config/config.yaml``) and the ``--config`` values, when
      Snakemake runs in the workflow's folder ``basedir`` (the repository: the Quick start's
      ``snakemake``) or with ``--config default_study=true``. Elsewhere (``-s
      path/to/Snakefile`` in another folder) a forgotten ``--configfile`` would plan the whole
      default study there: that is refused with what to do.

    Raises
    ------
    ConfigError
        A study file that does not read strictly, or no study given outside the workflow's
        folder.
    """
    overrides = dict(overrides)
    opt_in = overrides.pop(DEFAULT_STUDY_KEY, False)
    if configfiles:
        study: dict = {}
        for file in configfiles:
            study = deep_merge(study, load_yaml(file))
    elif opt_in is True or str(opt_in).lower() == "true" or (
            Path(workdir).resolve() == Path(basedir).resolve()):
        study = load_yaml(DEFAULT_CONFIG_PATH)
    else:
        raise NoStudyGiven(workdir, basedir)
    return deep_merge(study, overrides)


class NoStudyGiven(ConfigError):
    """No ``--configfile``, outside the workflow's folder, without ``default_study=true``."""

    def __init__(self, workdir: str | Path, basedir: str | Path):
        super().__init__("--configfile", None, "no study given")
        ValueError.__init__(
            self, f"no study given, and {Path(workdir).resolve()} is not the workflow's folder "
            f"({Path(basedir).resolve()}): give --configfile PATH of a study, or add --config "
            f"{DEFAULT_STUDY_KEY}=true to run the default study (config/config.yaml) here")


def use_study(config: dict, configfiles: list, overrides: Mapping, basedir: str | Path) -> None:
    """Replace Snakemake's global ``config`` by :func:`study_config` (from the working folder);
    on a :class:`~pipeline.config.errors.ConfigError` print it and stop, before anything is
    planned."""
    try:
        study = study_config(configfiles, overrides, Path.cwd(), basedir)
    except ConfigError as exc:
        _stop(exc)
    config.clear()
    config.update(study)


def check_configfiles(files) -> None:
    """Read every ``--configfile`` strictly, before Snakemake reads it; on a
    :class:`~pipeline.config.errors.ConfigError` print it and stop.

    Snakemake reads the config files before the Snakefile runs
    (``snakemake.settings.types.ConfigSettings``, from ``snakemake.cli.args_to_api``): a
    missing file ends there in a ``FileNotFoundError`` traceback and a YAML syntax error in a
    message without file or line. The workflow profile (``profiles/default/config.yaml``, read
    before that) calls this function: each file then ends in one line naming the file, line
    and column and what to do (:mod:`pipeline.config.yaml_text`).
    """
    for file in files:
        try:
            load_yaml(file)
        except ConfigError as exc:
            _stop(exc)


def _stop(exc: ConfigError):
    print(f"\nStudy configuration error: {exc}\n", file=sys.stderr)
    raise SystemExit(1) from None


def load_study(config: dict, base_dir: str | Path) -> Study:
    """Validate the study; on a :class:`~pipeline.config.errors.ConfigError` print it and stop.

    Each :class:`~pipeline.config.errors.ConfigWarning` of the study is printed to standard
    error ("Study configuration warning: ..."), and the study runs; the warnings found before
    an error are printed before it. Nothing is computed and no
    file is written before this returns.
    """
    try:
        study = prepare_study(config, base_dir)
    except ConfigError as exc:
        for warning in exc.warnings:  # found before the error, possibly its cause
            print(f"Study configuration warning: {warning}", file=sys.stderr)
        print(f"\nStudy configuration error: {exc}\n", file=sys.stderr)
        raise SystemExit(1) from None
    for warning in study.warnings:
        print(f"Study configuration warning: {warning}", file=sys.stderr)
    return study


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


def report_argument(study: Study) -> SliceArgument:
    """The report's ``--study`` argument (:func:`report_study`), out of Snakemake's params
    record like a slice (:class:`SliceArgument`)."""
    return SliceArgument(report_study(study))


def report_hash(study: Study) -> str:
    """The report rule's ``config`` param: SHA-256 of :func:`report_study` (what Snakemake's
    ``params`` rerun trigger records for the report)."""
    return hashlib.sha256(report_study(study).encode("utf-8")).hexdigest()


def _case(study: Study, wildcards) -> Case:
    try:
        return study.case(wildcards.case)
    except KeyError:
        raise ValueError(f"unknown case {wildcards.case!r}; the study has "
                         f"{sorted(study.cases)}") from None


def _slice(stage: str, study: Study, wildcards) -> dict:
    """The config slice the job of ``stage`` reads (:mod:`pipeline.study.slices`)."""
    if stage == "findings":  # study-wide: no wildcards
        return findings_slice(study.cases.values())
    case = _case(study, wildcards)
    if stage == "model":
        return model_slice(case, wildcards.torque)
    if stage == "basis":
        return basis_slice(case, wildcards.torque)
    if stage == "modes":
        return modes_slice(case, wildcards.torque)
    if stage == "response":
        return response_slice(case, wildcards.torque, wildcards.block)
    if stage == "spectra":
        return spectra_slice(case, wildcards.torque, wildcards.block)
    makers = {"ste": ste_slice, "stiffness": stiffness_slice}
    return makers[stage](case, wildcards.mesh, wildcards.torque)


def slice_json(stage: str, study: Study, wildcards) -> str:
    """Canonical JSON of the config slice the job of ``stage`` reads."""
    return canonical_json(_slice(stage, study, wildcards))


@dataclass(frozen=True)
class SliceArgument:
    """The ``--slice`` argument of a job: its config slice as canonical JSON (``str()``).

    Not a ``str``: Snakemake records only params of builtin types in its metadata (and prints
    a changed one whole in the rerun reason, some kB per job), so the slice itself stays out
    of the record; the rule's ``config`` param (:func:`slice_hash`) stands for it there.
    """

    text: str

    def __str__(self) -> str:
        return self.text


def slice_argument(stage: str, study: Study, wildcards) -> SliceArgument:
    """The ``--slice`` argument of the job of ``stage`` (:class:`SliceArgument`)."""
    return SliceArgument(slice_json(stage, study, wildcards))


#: Result files already compared (once per job and Snakemake process).
_REPORTED: set[str] = set()


def recorded_params(workflow) -> Callable[[str], list | None]:
    """The params Snakemake recorded for an output file (``workflow.persistence.params``), or
    None when it has no record (or no persistence yet): ``slice_hash``'s shortcut, which
    reads a result file only for a job whose recorded params lack its new hash."""
    def recorded(path: str) -> list | None:
        persistence = getattr(workflow, "persistence", None)
        if persistence is None:
            return None
        from snakemake.io import IOFile  # the record's key is Snakemake's file object

        try:
            return persistence.params(IOFile(path))
        except (OSError, ValueError, TypeError, AssertionError):
            return None  # no readable record (another Snakemake): read the result file instead

    return recorded


def slice_hash(stage: str, study: Study, wildcards,
               recorded: Callable[[str], list | None] | None = None) -> str:
    """The rule's ``config`` param: SHA-256 of the job's config slice, the value Snakemake's
    ``params`` rerun trigger records and compares (the result file's ``config_hash`` too).

    When the job's result file exists and holds another slice, the changed keys are printed
    once to stderr (:func:`changed_keys`), as the rerun's reason, for example
    ``model (case optimal, torque 955): config changed: gears.wheel.face_width 0.03 → 0.035``.
    ``recorded`` (:func:`recorded_params`): when Snakemake's record of the file holds this
    hash, nothing is read (the common case: a plan of thousands of unchanged jobs opens no
    file); else only the file's attributes are read (netCDF4, ~6 ms CPU), and the slices are
    compared only when the hashes differ.
    """
    piece = _slice(stage, study, wildcards)
    digest = config_hash(piece)
    path = Path(PATTERNS[stage].format(**dict(wildcards.items())))
    if str(path) in _REPORTED:
        return digest
    _REPORTED.add(str(path))
    params = recorded(str(path)) if recorded is not None else None
    if params is not None and repr(digest) in params:
        return digest
    if path.is_file():
        stored = _stored_slice(path, digest)
        if stored is not None:
            # a case's merged study sits under case_config: name its keys as the study does
            changes = [(key.removeprefix("case_config."), a, b)
                       for key, a, b in changed_keys(stored, _plain(piece))]
            print(f"{_job_label(stage, wildcards)}: config changed: {changes_text(changes)}",
                  file=sys.stderr)
    return digest


def _plain(piece) -> object:
    """The slice as its JSON reads back (tuples as lists, numpy scalars as numbers)."""
    return json.loads(canonical_json(piece))


def _stored_slice(path: Path, digest: str):
    """The config slice stored in the result file ``path``, or None when its ``config_hash``
    is ``digest`` (unchanged) or the file holds no readable slice."""
    import netCDF4  # only when a result exists: a fresh plan does not load it

    try:
        with netCDF4.Dataset(path) as ds:
            if getattr(ds, "config_hash", None) == digest:
                return None
            text = getattr(ds, "config_slice", None)
    except OSError:  # a file being written, or not NetCDF: Snakemake decides alone
        return None
    return json.loads(text) if text else None


def _job_label(stage: str, wildcards) -> str:
    names = ("case", "mesh", "torque", "block")
    values = dict(wildcards.items())
    return f"{stage} ({', '.join(f'{n} {values[n]}' for n in names if n in values)})"


def changed_keys(old, new, prefix: str = "") -> list[tuple[str, object, object]]:
    """The entries that differ between two config slices: (dotted key, old, new), sorted by
    key; a key only in one slice has :data:`MISSING` on the other side. Lists of equal length
    are compared item by item (``speeds[2]``), others whole."""
    if isinstance(old, dict) and isinstance(new, dict):
        found = []
        for key in sorted(set(old) | set(new)):
            name = f"{prefix}.{key}" if prefix else str(key)
            found += changed_keys(old.get(key, MISSING), new.get(key, MISSING), name)
        return found
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        found = []
        for index, (a, b) in enumerate(zip(old, new, strict=True)):
            found += changed_keys(a, b, f"{prefix}[{index}]")
        return found
    return [] if old == new else [(prefix or "<slice>", old, new)]


class _Missing:
    def __repr__(self) -> str:
        return "(none)"


#: Placeholder of a key absent from one side of :func:`changed_keys`.
MISSING = _Missing()


def changes_text(changes: list[tuple[str, object, object]], limit: int = 6) -> str:
    """``key old → new`` of the first ``limit`` changes, then how many more.

    Numbers are shown with 12 significant digits (``2e+08``), in full where that hides the
    change; other values as JSON, cut at 60 characters.
    """
    def shown(value, digits: int | None) -> str:
        if value is MISSING:
            return repr(value)
        if isinstance(value, float) and digits is not None:
            return f"{value:.{digits}g}"
        text = json.dumps(value, ensure_ascii=False)
        return text if len(text) <= 60 else text[:57] + "..."

    parts = []
    for key, old, new in changes[:limit]:
        digits = 12 if shown(old, 12) != shown(new, 12) else None
        parts.append(f"{key} {shown(old, digits)} → {shown(new, digits)}")
    if len(changes) > limit:
        parts.append(f"and {len(changes) - limit} more")
    return "; ".join(parts) if parts else "(the same slice, another hash)"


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
