"""Stage ``ste_figure``: the figure of the ste and stiffness stages of one mesh of one case
over the swept torques (:func:`pipeline.plots.ste.ste_figure`: loaded STE, mesh stiffness,
tooth-pair load sharing, peak-to-peak STE versus torque).

Command line::

    python -m pipeline.stages.ste_figure --stiffness T500.nc T955.nc --ste T500.nc T955.nc
        --output f.png
"""

from __future__ import annotations

import argparse
import sys

from pipeline.cli import run_main
from pipeline.io import read_dataset
from pipeline.plots.ste import ste_figure


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pipeline.stages.ste_figure",
                                     description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--stiffness", nargs="+", required=True, help="stiffness-stage files")
    parser.add_argument("--ste", nargs="+", required=True, help="ste-stage files (same order)")
    parser.add_argument("--output", required=True, help="PNG file to write")
    parser.add_argument("--title", default="", help="figure title")
    args = parser.parse_args(argv)
    fig = ste_figure([read_dataset(p, stage="stiffness") for p in args.stiffness],
                     [read_dataset(p, stage="ste") for p in args.ste], args.title)
    fig.savefig(args.output, dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, "ste_figure"))
