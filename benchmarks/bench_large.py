"""Benchmark of a large synthetic gearbox (benchmarks/large_gearbox.py) through the stages.

    python benchmarks/bench_large.py                      # 8 stages, 90 elements, 200 speeds
    python benchmarks/bench_large.py --speeds 4 --profile # where the response's time goes
    python benchmarks/bench_large.py --output bench_large.json

Runs the computing stages in process exactly as the workflow's jobs call them (ste and
stiffness per mesh, model, basis, modes, response of the one speed block; the stage functions
of pipeline.stages, without the NetCDF files), and prints per stage the wall time, the CPU
time of the process (the machine may be shared: CPU time is the figure to compare) and the
peak resident memory so far (ru_maxrss, monotonic). ``--profile`` adds the cProfile of the
response stage (top functions by cumulative time). Target of issue #13 item 7: a 200-speed
sweep at one torque ≤ 120 s with peak memory ≤ 2 GB on 2 cores.

Measured (``PYTHONPATH=$PWD OPENBLAS_NUM_THREADS=1 python benchmarks/bench_large.py``;
examples/large/study.yaml: 8 stages, 11 shafts, 5,478 DoF, 56 basis modes, spectral
iteration, N = 1; 2 cores shared with other jobs, load 3.3): ste + stiffness 0.03 s CPU,
model 0.13 s, basis 1.0 s, modes 1.6 s, response 9.0 s CPU (15.6 s wall, 78 ms per speed),
peak 461 MB: both targets met. Before the receptances were evaluated once per distinct
frequency (the same command on commit a0555bc, 16 speeds: response 21.5 s CPU and 1.71 GB
where it now takes 1.2 s and 375 MB; 200 speeds: 339 s CPU), the modal receptances
G = A Φ q(ω) + A R (+ iω B …) were formed at all 6,561 lattice points of every speed
(1.7e9 complex multiply-adds and a 242 MB array per speed) although the 8 meshes' lattice
(mesh frequencies 3:2, weights w = (3, 2, 3, 2, …)) has only 21 distinct |k·w|; and the
spectral iteration held the outputs at every lattice point of every speed of the block until
the end (30 MB per speed: 12.9 GB at 200 speeds once the receptances were cached). Where the
response's time goes now (``--profile``, 200 speeds: 16.1 s wall, 9.2 s CPU):

- 37 % in the output map (``point_receptances``' ``out_fn``): the outputs at every lattice
  point, 6,561 points × 8 mesh forces × 288 output rows (24 bearings and couplings × 6, two
  operators) per speed, 3e9 complex multiply-adds for the block;
- 25 % in the Neumann iteration (H applied per lattice point and the sparse coupling T, about
  10 iterations per speed), 16 % in the receptances (21 frequencies per speed: dense modal
  solves, the output rows, H mapped back to the 6,561 points), 8 % in summing the lattice
  points into the 20 lines, 5 % in rebuilding the damped model, 5 % in the monodromy
  stability check. The peak memory is the stage's inputs (model, basis) plus one chunk's
  per-point outputs (30 MB per speed) and H (6.7 MB per speed).
- With ``solver.method: harmonic_balance`` the reduced system (52,488 unknowns) goes to one
  sparse LU per speed, whose fill-in on the 8-axis lattice is the cost: more than 3.5 min
  CPU and 2.8 GB before the first speed finished (stopped); the whole response stage takes
  35 s CPU (0.95 GB) for 2 speeds at 7 meshes (15,309 unknowns), 1.3 s at 6.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import logging
import pstats
import resource
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))

from large_gearbox import large_gearbox  # noqa: E402

from pipeline.stages.basis import compute_basis  # noqa: E402
from pipeline.stages.model import compute_model  # noqa: E402
from pipeline.stages.modes import compute_modes  # noqa: E402
from pipeline.stages.response import compute_response  # noqa: E402
from pipeline.stages.ste import compute_ste  # noqa: E402
from pipeline.stages.stiffness import compute_stiffness  # noqa: E402
from pipeline.study.cases import prepare_study  # noqa: E402
from pipeline.study.slices import (  # noqa: E402
    basis_slice,
    modes_slice,
    response_slice,
    ste_slice,
)


def peak_mb() -> float:
    """Peak resident memory of this process so far [MB] (Linux ru_maxrss is in kB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


class Timer:
    """Wall and CPU seconds of one stage, and the peak memory after it."""

    def __init__(self, rows: list, name: str):
        self.rows, self.name = rows, name

    def __enter__(self):
        self.wall, self.cpu = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *exc):
        row = {"stage": self.name, "wall_s": time.perf_counter() - self.wall,
               "cpu_s": time.process_time() - self.cpu, "peak_mb": peak_mb()}
        self.rows.append(row)
        print(f"{row['stage']:<16} wall {row['wall_s']:8.2f} s   cpu {row['cpu_s']:8.2f} s   "
              f"peak {row['peak_mb']:7.0f} MB", flush=True)


def run(stages: int, elements: int, speeds: int, profile: bool,
        method: str = "spectral_iteration") -> dict:
    config = large_gearbox(stages, elements, speeds, method=method)
    rows: list[dict] = []
    with Timer(rows, "prepare_study"):
        case = prepare_study(config, REPO).case("base")
    label = case.torque_labels[0]
    with Timer(rows, "ste+stiffness"):
        stiffness = {m: compute_stiffness(compute_ste(ste_slice(case, m, label)))
                     for m in case.meshes}
    with Timer(rows, "model"):
        model = compute_model(case.config, stiffness, case.torque(label), case.name)
    with Timer(rows, "basis"):
        basis = compute_basis(basis_slice(case, label), model)
    with Timer(rows, "modes"):
        modes = compute_modes(modes_slice(case, label), model, basis)
    piece = response_slice(case, label, case.speed_blocks[0].name)
    profiler = cProfile.Profile() if profile else None
    with Timer(rows, "response"):
        if profiler:
            profiler.enable()
        response = compute_response(piece, model, basis)
        if profiler:
            profiler.disable()
    total_wall = sum(r["wall_s"] for r in rows)
    total_cpu = sum(r["cpu_s"] for r in rows)
    summary = {
        "stages": stages, "method": method, "elements_per_shaft": elements, "speeds": speeds,
        "shafts": len(config["shafts"]), "meshes": len(config["meshes"]),
        "dof": int(model.sizes["dof"]), "basis_modes": int(basis.sizes["mode"]),
        "modes_kept": int(modes.sizes["mode"]), "lines": int(response.sizes["line"]),
        "rows": rows, "total_wall_s": total_wall, "total_cpu_s": total_cpu,
        "peak_mb": peak_mb(),
        "response_ms_per_speed": 1e3 * rows[-1]["wall_s"] / speeds,
    }
    print(f"{summary['shafts']} shafts, {summary['meshes']} meshes, {summary['dof']} DoF, "
          f"{summary['basis_modes']} basis modes, {summary['lines']} response lines")
    print(f"total: wall {total_wall:.1f} s, cpu {total_cpu:.1f} s, peak {summary['peak_mb']:.0f} "
          f"MB; response {summary['response_ms_per_speed']:.0f} ms per speed "
          f"(target: 200 speeds ≤ 120 s, ≤ 2 GB)")
    if profiler:
        text = io.StringIO()
        pstats.Stats(profiler, stream=text).sort_stats("cumulative").print_stats(30)
        summary["response_profile"] = text.getvalue()
        print(text.getvalue())
    return summary


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stages", type=int, default=8)
    parser.add_argument("--elements-per-shaft", type=int, default=90)
    parser.add_argument("--speeds", type=int, default=200)
    parser.add_argument("--method", default="spectral_iteration",
                        choices=("harmonic_balance", "spectral_iteration", "newmark"))
    parser.add_argument("--profile", action="store_true")
    parser.add_argument("--output", type=Path, help="also write the figures as JSON here")
    parser.add_argument("--log", action="store_true", help="the stages' progress log (INFO)")
    args = parser.parse_args(argv)
    if args.log:
        logging.basicConfig(level=logging.INFO, format="%(relativeCreated)9.0f ms %(message)s")
    summary = run(args.stages, args.elements_per_shaft, args.speeds, args.profile, args.method)
    if args.output:
        args.output.write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
