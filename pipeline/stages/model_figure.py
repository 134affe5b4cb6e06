"""Stage ``model_figure``: the figure of an assembled drive train from a ``model`` stage result
(:func:`pipeline.plots.drivetrain.drivetrain_figure`: shafts, gears, bearings, mesh points and
forces in three views of the housing frame).

Command line::

    python -m pipeline.stages.model_figure --model results/optimal/model/T955.nc --output fig.png
"""

from __future__ import annotations

import argparse
import sys

from pipeline.cli import run_main
from pipeline.io import read_dataset
from pipeline.plots.drivetrain import drivetrain_figure


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pipeline.stages.model_figure",
                                     description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--model", required=True, help="result of the model stage")
    parser.add_argument("--output", required=True, help="PNG file to write")
    args = parser.parse_args(argv)
    ds = read_dataset(args.model, stage="model")
    count = ds.sizes["dof"]
    fig = drivetrain_figure(ds, f"Drive-train model: {count // 6} nodes, {count} DoF, "
                            f"{ds.sizes['bearing']} bearings, {ds.sizes['mesh']} meshes")
    fig.savefig(args.output, dpi=130)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, "model_figure"))
