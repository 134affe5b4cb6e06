"""Provenance: fingerprints of the code each stage runs.

A rule of the workflow passes, next to the canonical JSON of its config slice, the fingerprint
of the ``pipeline`` modules its stage uses, so that Snakemake's ``params`` trigger reruns a
stage when its own code changes, and only then.

Every result file records what produced it (:func:`pipeline.io.write_dataset`); this module
prints it::

    python -m pipeline.provenance results/optimal/response/T500/nominal.nc [FILE ...]

shows, per file, the stage, the package version, the code fingerprint, the config hash, the
dependency versions and the config slice (pretty-printed JSON). A file that is not a result
(not NetCDF, or NetCDF without the provenance attributes) gets one line on standard error,
``FILE: ...``, and the exit status is 1 if any file was not a result.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import textwrap
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent

#: The files every stage writes its result with (NetCDF, provenance, the shared command line).
_WRITE = ("cli.py", "io.py", "canonical.py", "registry.py")

#: The drive train of the model file and what reads it back (the model stage and every stage
#: that builds its system from the model file).
_TRAIN = ("stages/model.py", "study/train.py", "study/train_spec.py", "study/layout.py",
          "study/damping.py", "config/errors.py", "fem", "modal", "gears/geometry.py",
          "gears/spec.py", "excitation/face.py", "signal/fourier.py", "numerics.py")

#: the gear and mesh summary (:mod:`pipeline.gears.summary`: the analytic model's geometry,
#: not its tooth contact) that the ste stage writes and the report reads back
_GEAR_SUMMARY = ("gears/summary.py", "gears/geometry.py", "gears/mesh_geometry.py",
                 "gears/profile.py", "gears/bevel.py", "gears/spec.py", "gears/errors.py")
#: what every ste run needs for it: the summary and the gears as the analytic model reads them
_SUMMARY = (*_GEAR_SUMMARY, "study/pair.py")

#: Modules (files or sub-packages of ``pipeline``) each stage's result depends on;
#: ``tests/test_provenance.py`` checks that every ``pipeline`` module these files import is
#: listed. No stage imports the configuration checks (:mod:`pipeline.study.checks`): they run
#: when the workflow loads the study, before any job. The ``ste`` stage depends on its
#: excitation method's modules only: an edit to the analytic tooth contact model does not
#: rerun synthetic or tabulated meshes. Every method's run converts its slice with
#: ``study/ste_inputs.py`` (the measuring geometry, the synthetic and table excitations) and
#: ``study/pair.py`` (the gears as the analytic model reads them), and writes the gear and
#: mesh summary (:data:`_SUMMARY`: the model's geometry, not its tooth contact).
STAGE_MODULES: dict[str, tuple[str, ...]] = {
    "ste:synthetic": ("stages/ste.py", "study/ste_inputs.py", *_WRITE, *_SUMMARY,
                      "excitation/synthetic.py", "excitation/lines.py", "signal/fourier.py"),
    "ste:table": ("stages/ste.py", "study/ste_inputs.py", *_WRITE, *_SUMMARY,
                  "excitation/table.py", "excitation/cubic.py", "excitation/lines.py",
                  "signal/fourier.py"),
    "ste:analytic": ("stages/ste.py", "study/ste_inputs.py", *_WRITE, "gears",
                     "study/pair.py"),
    "stiffness": ("stages/stiffness.py", "signal/fourier.py", "excitation/lines.py", *_WRITE),
    "model": (*_TRAIN, *_WRITE),
    "model_figure": ("stages/model_figure.py", "plots/drivetrain.py", *_WRITE),
    "basis": ("stages/basis.py", *_TRAIN, *_WRITE),
    "modes": ("stages/modes.py", "stages/basis.py", "study/speeds.py", *_TRAIN, *_WRITE),
    "response": ("stages/response.py", "stages/basis.py", "study/speeds.py", "study/solver.py",
                 "dynamics", *_TRAIN, *_WRITE),
    "spectra": ("stages/spectra.py", "stages/export.py", "exchange/nastran.py",
                "exchange/load_lines.py",
                "signal/lines.py", "signal/line_spectra.py", "signal/spectra_file.py", *_WRITE),
    "report": ("stages/report.py", "stages/report_view.py", "plots", "signal/lines.py",
               "signal/line_spectra.py", "signal/spectra_file.py", "signal/floor.py",
               "signal/dynamics_curves.py", "dynamics/contact.py",
               "paths.py", "study/speeds.py", "numerics.py", *_GEAR_SUMMARY, *_WRITE),
    "ste_figure": ("stages/ste_figure.py", "plots/ste.py", *_WRITE),
    # the findings rerun a speed of a block with the response stage's own set-up and solve
    "findings": ("stages/findings.py", "signal/floor.py", "signal/lines.py",
                 "signal/line_spectra.py", "signal/spectra_file.py", "paths.py",
                 "stages/response.py", "stages/basis.py", "study/speeds.py", "study/solver.py",
                 "dynamics", *_TRAIN, *_WRITE),
}


def code_fingerprint(stage: str) -> str:
    """SHA-256 (first 16 hex digits) of the source files of ``stage``'s modules.

    Parameters
    ----------
    stage : str
        A key of :data:`STAGE_MODULES` (``ste:<method>`` for the ste stage).
    """
    digest = hashlib.sha256()
    for entry in STAGE_MODULES[stage]:
        path = PACKAGE_DIR / entry
        files = sorted(path.rglob("*.py")) if path.is_dir() else [path]
        for file in files:
            digest.update(str(file.relative_to(PACKAGE_DIR)).encode())
            digest.update(file.read_bytes())
    return digest.hexdigest()[:16]


#: Labels of the provenance attributes as :func:`describe` prints them, in that order.
_LABELS = (("stage", "stage"), ("pipeline_version", "pipeline version"),
           ("code_fingerprint", "code fingerprint"), ("config_hash", "config hash"))


class NotAResultError(ValueError):
    """A file that is not a stage result (not NetCDF, or without provenance attributes)."""


def read_provenance(path: str | Path) -> dict[str, str]:
    """The provenance attributes (:data:`pipeline.io.PROVENANCE_KEYS`) of the result ``path``.

    Raises
    ------
    NotAResultError
        ``path`` is missing, not a NetCDF file, or has no ``stage`` and ``config_slice``
        attributes.
    """
    import netCDF4  # not at module level: the workflow imports this module for the fingerprints

    from pipeline.io import PROVENANCE_KEYS

    try:
        with netCDF4.Dataset(path) as ds:
            attrs = {key: ds.getncattr(key) for key in ds.ncattrs()}
    except (OSError, ValueError):
        reason = "no such file" if not Path(path).exists() else "not a NetCDF file"
        raise NotAResultError(f"{path}: {reason}; a pipeline result is a NetCDF file under "
                              f"results/") from None
    if "stage" not in attrs or "config_slice" not in attrs:
        raise NotAResultError(f"{path}: a NetCDF file without the provenance attributes of a "
                              f"pipeline result (stage, config_slice)")
    return {key: str(attrs[key]) for key in PROVENANCE_KEYS if key in attrs}


def describe(path: str | Path, info: dict[str, str]) -> str:
    """Human-readable provenance of the result ``path`` (``info``: :func:`read_provenance`)."""
    lines = [str(path)]
    lines += [f"  {label:<17} {info.get(key, '(not recorded)')}" for key, label in _LABELS]
    if "dependency_versions" in info:
        versions = json.loads(info["dependency_versions"])   # python first, then by name
        names = sorted(versions, key=lambda name: (name != "python", name.lower()))
        text = ", ".join(f"{name} {versions[name]}" for name in names)
    else:
        text = "(not recorded: written before pipeline.io recorded them)"
    lines.append(f"  {'dependencies':<17} {text}")
    piece = json.dumps(json.loads(info["config_slice"]), indent=2, sort_keys=True,
                       ensure_ascii=False)
    lines.append("  config slice:")
    lines.append(textwrap.indent(piece, "    "))
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """``python -m pipeline.provenance FILE [FILE ...]``: print each result's provenance;
    exit status 1 if a file is not a result (one line on standard error for each)."""
    parser = argparse.ArgumentParser(prog="python -m pipeline.provenance",
                                     description="Print what produced pipeline result files.")
    parser.add_argument("files", nargs="+", metavar="FILE", help="NetCDF result file")
    args = parser.parse_args(argv)
    status, printed = 0, False
    for path in args.files:
        try:
            text = describe(path, read_provenance(path))
        except NotAResultError as error:
            print(f"error: {error}", file=sys.stderr)
            status = 1
            continue
        print(("\n" if printed else "") + text)   # a blank line between files
        printed = True
    return status


if __name__ == "__main__":
    sys.exit(main())
