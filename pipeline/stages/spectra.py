"""The ``spectra`` stage: line spectra of one response file, and the bearing-load exports.

Reads a response-stage file (one case, torque and speed block, docs/conventions.md §5) and
writes :func:`pipeline.signal.line_spectra.compute_spectra` of it (merged lines, order
labels, RMS, peak-to-peak, dominant lines; conventions in :mod:`pipeline.signal.lines`) less
what the complex lines give back exactly (magnitudes, phases, levels:
:func:`~pipeline.signal.line_spectra.stored_spectra`) and less the merged lines themselves,
which the response file gives back exactly (:func:`pipeline.signal.spectra_file.spectra_file`;
a reader opens both with :func:`pipeline.signal.spectra_file.read_spectra`), with the time
histories of the speeds
``spectra.time_histories_rpm`` only (any other is
:func:`~pipeline.signal.line_spectra.time_history` of the lines); with ``--export`` the same
job writes the CSV, NetCDF and Nastran files of the block's speeds ``export.speeds_rpm``
(:func:`pipeline.stages.export.export_case`).

**Command line** (the stage rule)::

    python -m pipeline.stages.spectra --input response.nc --slice JSON --code FP --output s.nc

Options are read from the slice (top level or under ``spectra``): ``merge_rtol``,
``n_dominant``, ``samples_per_cycle``, ``max_samples``, ``time_histories_rpm`` (defaults as
:func:`~pipeline.signal.line_spectra.compute_spectra`), and ``export.speeds_rpm`` (default:
every speed); unknown keys are ignored. Unstable speeds (``stable`` = 0) are flagged in the
file and logged as a warning.
"""

from __future__ import annotations

import json
import logging
import sys
from collections.abc import Mapping, Sequence

from pipeline.cli import run_main, run_stage, stage_parser
from pipeline.io import needs, read_dataset
from pipeline.signal.line_spectra import compute_spectra
from pipeline.signal.spectra_file import spectra_file
from pipeline.stages.export import export_case

__all__ = ["export_speeds", "main", "options_from_slice"]


def options_from_slice(piece: Mapping) -> dict[str, float | int | str | list[float]]:
    """Keyword arguments of :func:`compute_spectra` found in a config slice (top level or
    under ``spectra``): merge_rtol → rtol, n_dominant, samples_per_cycle, max_samples,
    time_histories_rpm (a list of rpm or ``"all"``)."""
    src = dict(piece.get("spectra", {})) if isinstance(piece.get("spectra"), Mapping) else {}
    src = {**{k: v for k, v in piece.items() if k != "spectra"}, **src}
    out: dict[str, float | int | str | list[float]] = {}
    if "merge_rtol" in src:
        out["rtol"] = float(src["merge_rtol"])
    for key in ("n_dominant", "samples_per_cycle", "max_samples"):
        if key in src:
            out[key] = int(src[key])
    if "time_histories_rpm" in src:
        value = src["time_histories_rpm"]
        out["time_histories_rpm"] = value if isinstance(value, str) else [float(v)
                                                                          for v in value]
    return out


def export_speeds(piece: Mapping) -> str | list[float]:
    """``export.speeds_rpm`` of a config slice (a list of rpm or ``"all"``; every speed when
    the slice has none)."""
    value = piece["export"]["speeds_rpm"] if "export" in piece else "all"
    return value if isinstance(value, str) else [float(v) for v in value]


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point of the spectra stage (see the module docstring)."""
    parser = stage_parser("pipeline.stages.spectra", __doc__, slice_required=False)
    parser.add_argument("--input", required=True, help="response-stage NetCDF file")
    parser.add_argument("--export", default=None,
                        help="also export the bearing loads (CSV, NetCDF, Nastran) to this folder")
    parser.add_argument("--case", default="", help="case name (export file names)")
    parser.add_argument("--torque", type=float, default=None, help="input torque [N*m] (export)")
    args = parser.parse_args(argv)
    log = logging.getLogger("pipeline.stages.spectra")
    response = read_dataset(args.input, stage="response", require=needs("spectra", "response"))
    full = {}

    def compute(piece):
        full["spectra"] = compute_spectra(response, **options_from_slice(piece))
        return spectra_file(full["spectra"], response)

    run_stage("spectra", args, compute, log)
    ds = full["spectra"]
    if args.export:
        piece = json.loads(args.slice)
        files = export_case(ds, args.export, case=args.case, torque=args.torque,
                            block=str(piece.get("block", "block")),
                            speeds=export_speeds(piece), config_slice=piece, code=args.code)
        log.info("export to %s: %s", args.export, files)
    if ds.attrs["unstable_speeds_rpm"] != "none":
        log.warning("unstable speeds (flagged, no valid spectrum): %s rpm",
                    ds.attrs["unstable_speeds_rpm"])
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, "spectra"))
