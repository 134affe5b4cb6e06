"""Cost of the shaft-order (sideband) lattice on the default study.

    python benchmarks/bench_sidebands.py [--cases designed optimal] [--save DIR]
        [--shaft-harmonics J ...] [--speeds N]

For each case (955 N*m, the nominal speed block thinned to ``--speeds`` speeds) and each
``solver.shaft_harmonics`` J: lattice points, reported lines, shaft-order dimensions, seconds
per speed of :func:`pipeline.stages.response.compute_response` (best of 2) and, with ``--save``, the
response files (to compare two code versions line by line). Print-only: no assertion.
"""

from __future__ import annotations

import argparse
import copy
import sys
import time
from pathlib import Path

import numpy as np


def main(argv=None) -> int:
    from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
    from pipeline.stages.basis import compute_basis
    from pipeline.stages.model import compute_model
    from pipeline.stages.response import compute_response
    from pipeline.stages.ste import compute_ste
    from pipeline.stages.stiffness import compute_stiffness
    from pipeline.study.cases import prepare_study
    from pipeline.study.slices import basis_slice, response_slice, ste_slice

    parser = argparse.ArgumentParser()
    parser.add_argument("--cases", nargs="+", default=["designed", "optimal"])
    parser.add_argument("--shaft-harmonics", nargs="+", type=int, default=[None])
    parser.add_argument("--speeds", type=int, default=8)
    parser.add_argument("--save", default=None)
    args = parser.parse_args(argv)
    study = prepare_study(load_yaml(DEFAULT_CONFIG_PATH),
                              DEFAULT_CONFIG_PATH.parent)
    for name in args.cases:
        case = study.case(name)
        start = time.perf_counter()
        lines = {m: compute_stiffness(compute_ste(ste_slice(case, m, "955")))
                 for m in case.meshes}
        model_ds = compute_model(case.config, lines, 955.0, case.name)
        basis_ds = compute_basis(basis_slice(case, "955"), model_ds)
        print(f"{name}: ste + stiffness + model {time.perf_counter() - start:.1f} s; orders "
              f"stored {model_ds['order'].size} (max {float(model_ds['order'].max()):.4g}, "
              f"step {float(np.diff(model_ds['order'].values).min()):.4g})")
        for j in args.shaft_harmonics:
            piece = copy.deepcopy(response_slice(case, "955", case.speed_blocks[-1].name))
            piece["block"] = {**piece["block"], "num": args.speeds}
            if j is not None:
                piece["solver"]["shaft_harmonics"] = j
            best, ds = np.inf, None
            for _ in range(2):
                t0 = time.perf_counter()
                ds = compute_response(piece, model_ds, basis_ds)
                best = min(best, time.perf_counter() - t0)
            shafts = int((np.abs(ds["shaft_order"].values).max(axis=0) > 0).sum()) \
                if "shaft_order" in ds else 0
            print(f"  J = {j}: {ds.attrs.get('diagnostic_lattice_points')} lattice points, "
                  f"{ds.sizes['line']} lines, {shafts} shaft dimension(s), "
                  f"{best / args.speeds * 1e3:.1f} ms per speed ({args.speeds} speeds)")
            if args.save:
                Path(args.save).mkdir(parents=True, exist_ok=True)
                ds.to_netcdf(Path(args.save) / f"{name}_J{j}.nc", auto_complex=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
