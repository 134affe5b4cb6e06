"""The ``response`` stage on a long speed block, as the workflow runs it (prints figures, never
asserts times).

    python benchmarks/bench_response_stage.py [--speeds 2000] [--case realistic]
        [--torque 955] [--start 1000] [--stop 7000] [--repeat 3] [--profile 25]

Builds the default study's (``config/config.yaml``) ste, stiffness, model and basis results for
one case and torque with the stage functions, writes the model and basis files and reads them
back (:func:`pipeline.io.read_dataset`, as the stage's command line does), then times
:func:`pipeline.stages.response.compute_response` on the case's response slice
(:func:`pipeline.study.slices.response_slice`, JSON round trip) whose block is replaced by
``--speeds`` speeds from ``--start`` to ``--stop`` rpm, and the writing of its result
(:func:`pipeline.io.write_dataset`). The machine may be shared: the figures are the best of
``--repeat`` runs in CPU time of this process (:func:`time.process_time`; wall time beside
it). ``--profile K`` runs the stage once more under cProfile and prints the K entries of
largest cumulative time, and the K of largest own time.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import logging
import pstats
import sys
import tempfile
import time
from pathlib import Path

from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.io import read_dataset, write_dataset
from pipeline.stages.basis import compute_basis
from pipeline.stages.model import compute_model
from pipeline.stages.response import compute_response
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import (
    basis_slice,
    model_slice,
    response_slice,
    ste_slice,
)


def stage_inputs(case_name: str, torque: str, folder: Path):
    """(case, model file dataset, basis file dataset) of the default study, through files."""
    study = prepare_study(load_yaml(DEFAULT_CONFIG_PATH), DEFAULT_CONFIG_PATH.parent)
    case = study.case(case_name)
    label = next(x for x in case.torque_labels if float(case.torque(x)) == float(torque))
    stiffness = {}
    for mesh in case.meshes:
        stiffness[mesh] = compute_stiffness(compute_ste(ste_slice(case, mesh, label)))
    piece = model_slice(case, label)
    model_ds = compute_model(piece["case_config"], stiffness, piece["input_torque"],
                             piece["case"])
    write_dataset(model_ds, folder / "model.nc", stage="model", config_slice=piece)
    model_ds = read_dataset(folder / "model.nc")
    piece = basis_slice(case, label)
    basis_ds = compute_basis(piece, model_ds)
    write_dataset(basis_ds, folder / "basis.nc", stage="basis", config_slice=piece)
    return case, label, model_ds, read_dataset(folder / "basis.nc")


def timed(func, repeat: int):
    """(best CPU seconds, best wall seconds, last result) of ``repeat`` calls of ``func``."""
    cpu, wall, out = float("inf"), float("inf"), None
    for _ in range(repeat):
        c0, w0 = time.process_time(), time.perf_counter()
        out = func()
        cpu = min(cpu, time.process_time() - c0)
        wall = min(wall, time.perf_counter() - w0)
    return cpu, wall, out


def profile(func, top: int) -> str:
    """The ``top`` entries of largest cumulative and own time of one call of ``func``."""
    prof = cProfile.Profile()
    prof.enable()
    func()
    prof.disable()
    text = io.StringIO()
    stats = pstats.Stats(prof, stream=text).strip_dirs()
    stats.sort_stats("cumulative").print_stats(top)
    stats.sort_stats("tottime").print_stats(top)
    return text.getvalue()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=int, default=2000, help="speeds in the block")
    parser.add_argument("--case", default="realistic")
    parser.add_argument("--torque", default="955", help="input torque [N*m] of the study")
    parser.add_argument("--start", type=float, default=1000.0, help="first speed [rpm]")
    parser.add_argument("--stop", type=float, default=7000.0, help="last speed [rpm]")
    parser.add_argument("--repeat", type=int, default=3, help="runs; the best is reported")
    parser.add_argument("--profile", type=int, default=0, metavar="K",
                        help="print the K top cProfile entries of one more run")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.WARNING)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        c0 = time.process_time()
        case, label, model_ds, basis_ds = stage_inputs(args.case, args.torque, folder)
        print(f"inputs (ste, stiffness, model, basis through files): "
              f"{time.process_time() - c0:.2f} s CPU")
        piece = response_slice(case, label, case.speed_blocks[-1].name)
        piece["block"] = {"name": "bench", "start": args.start, "stop": args.stop,
                          "num": args.speeds}
        piece = json.loads(json.dumps(piece))            # as the command line receives it

        def stage():
            return compute_response(piece, model_ds, basis_ds)

        cpu, wall, ds = timed(stage, args.repeat)
        n = ds.sizes["speed"]
        print(f"response stage, case {args.case}, {label} N*m, {n} speeds "
              f"{args.start:g}-{args.stop:g} rpm, {ds.sizes['line']} lines, solver "
              f"{ds.attrs['solver']}: {cpu:.2f} s CPU ({1e3 * cpu / n:.2f} ms per speed), "
              f"{wall:.2f} s wall (best of {args.repeat})")
        out = folder / "response.nc"
        cpu_w, wall_w, _ = timed(lambda: write_dataset(ds, out, stage="response",
                                                       config_slice=piece), args.repeat)
        print(f"write_dataset: {cpu_w:.2f} s CPU ({1e3 * cpu_w / n:.2f} ms per speed), "
              f"{wall_w:.2f} s wall, {out.stat().st_size / 1e6:.1f} MB "
              f"({out.stat().st_size / 1e3 / n:.1f} kB per speed)")
        if args.profile:
            print(profile(stage, args.profile))
    return 0


if __name__ == "__main__":
    sys.exit(main())
