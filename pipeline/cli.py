"""The command line shared by the stages.

Every stage module runs as ``python -m pipeline.<stage> --slice JSON --code FP ... --output
FILE``: the rule passes the canonical JSON of the stage's config slice, the fingerprint of
the stage's code (:mod:`pipeline.provenance`), its input files and the output path. This
module holds that common layout, so that a stage's ``main`` only names its own inputs and the
one function it calls.
"""

from __future__ import annotations

import argparse
import json
import logging
from collections.abc import Callable

import xarray as xr

from pipeline.io import write_dataset

LOG_FORMAT = "%(asctime)s %(name)s %(levelname)s %(message)s"


def configure_logging() -> None:
    """Log INFO and above to standard error, one timestamped line per record (the rule's log)."""
    logging.basicConfig(level=logging.INFO, format=LOG_FORMAT)


def stage_parser(module: str, doc: str | None, *, slice_required: bool = True,
                 output_help: str = "NetCDF file to write") -> argparse.ArgumentParser:
    """Parser with the options every stage takes: ``--slice``, ``--code`` and ``--output``.

    Parameters
    ----------
    module : str
        Dotted module name, shown as ``python -m <module>`` in the help.
    doc : str or None
        The module docstring (the help text).
    slice_required : bool
        False for stages that can run without a config slice (it defaults to ``{}``).
    output_help : str
        Help text of ``--output``.
    """
    parser = argparse.ArgumentParser(prog=f"python -m {module}", description=doc,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--slice", required=slice_required, default="{}",
                        help="canonical JSON of the config slice")
    parser.add_argument("--code", default="", help="fingerprint of the stage's code")
    parser.add_argument("--output", required=True, help=output_help)
    return parser


def run_stage(stage: str, args: argparse.Namespace, compute: Callable[[dict], xr.Dataset],
              log: logging.Logger) -> xr.Dataset:
    """Read the slice of ``args``, call ``compute(slice)`` and write its dataset to
    ``args.output`` with the provenance of ``stage`` (:func:`pipeline.io.write_dataset`).

    Returns the dataset written.
    """
    configure_logging()
    piece = json.loads(args.slice)
    ds = compute(piece)
    write_dataset(ds, args.output, stage=stage, config_slice=piece, code_fingerprint=args.code)
    log.info("wrote %s", args.output)
    return ds



def run_main(main: Callable[[], int | None], stage: str) -> int:
    """Run a stage's ``main`` as its command line does; return the exit status.

    A problem the pipeline itself detects and explains (an exception class of a ``pipeline``
    module: a :class:`~pipeline.config.errors.ConfigError`, a damaged input
    (:class:`~pipeline.io.ResultFileError`), a singular system, a non-converged eigen-solution,
    ...) ends in one ``ERROR`` line of the rule's log naming the stage, and status 1: its
    message already says what is wrong and what to do. Any other exception is a fault of the
    pipeline: its traceback is logged in full, with a line saying so, and the status is 2.
    """
    configure_logging()
    log = logging.getLogger(f"pipeline.stages.{stage}")
    try:
        return int(main() or 0)
    except Exception as exc:  # noqa: BLE001 - every failure is reported, then the job fails
        if type(exc).__module__.startswith("pipeline."):
            log.error("%s stage stopped: %s: %s", stage, type(exc).__name__, exc)
            return 1
        log.exception("%s stage stopped on an unexpected error (a fault of the pipeline, not "
                      "of the study: please report it with this log)", stage)
        return 2
