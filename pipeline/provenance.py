"""Provenance: fingerprints of the code each stage runs.

A rule of the workflow passes, next to the canonical JSON of its config slice, the fingerprint
of the ``pipeline`` modules its stage uses, so that Snakemake's ``params`` trigger reruns a
stage when its own code changes, and only then.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent

#: The files every stage writes its result with (NetCDF, provenance, the shared command line).
_WRITE = ("cli.py", "io.py", "canonical.py", "registry.py")

#: Modules (files or sub-packages of ``pipeline``) each stage's result depends on;
#: ``tests/test_provenance.py`` checks that every ``pipeline`` module these files import is
#: listed. ``config.py`` is listed where a stage calls it at run time (speed blocks, the bevel
#: shaft angle); the modules the configuration checks import are not followed. The ``ste``
#: stage depends on its excitation method's modules only: an edit to the analytic tooth
#: contact model does not rerun synthetic or tabulated meshes.
STAGE_MODULES: dict[str, tuple[str, ...]] = {
    "ste:synthetic": ("ste.py", *_WRITE, "gears/geometry.py", "excitation/synthetic.py",
                      "excitation/lines.py", "signal/fourier.py"),
    "ste:table": ("ste.py", *_WRITE, "gears/geometry.py", "excitation/table.py",
                  "excitation/lines.py", "signal/fourier.py"),
    "ste:analytic": ("ste.py", *_WRITE, "gears"),
    "stiffness": ("stiffness.py", "signal/fourier.py", "excitation/lines.py", *_WRITE),
    "model": ("model.py", "damping.py", "fem", "modal", "gears/geometry.py", "gears/spec.py",
              "config.py", "excitation/face.py", "signal/fourier.py", *_WRITE),
    "model_figure": ("plots/drivetrain.py", *_WRITE),
    "basis": ("basis.py", "model.py", "damping.py", "modal", "fem", "gears/geometry.py",
              "gears/spec.py", "config.py", "excitation/face.py", "signal/fourier.py", *_WRITE),
    "response": ("response.py", "basis.py", "model.py", "damping.py", "dynamics", "fem", "modal",
                 "gears/geometry.py", "gears/spec.py", "config.py", "excitation/face.py",
                 "signal/fourier.py", *_WRITE),
    "spectra": ("spectra.py", "export.py", "export_nastran.py", "signal/lines.py",
                "signal/line_spectra.py", *_WRITE),
    "report": ("report.py", "plots", "signal/lines.py", "signal/line_spectra.py", "paths.py",
               "config.py", *_WRITE),
    "modes": ("modes.py", "basis.py", "model.py", "damping.py", "modal", "fem", "gears/geometry.py",
              "gears/spec.py", "config.py", "excitation/face.py", "signal/fourier.py", *_WRITE),
    "ste_figure": ("plots/ste.py", *_WRITE),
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
