"""Benchmark of the ste and stiffness stages and of the default study through Snakemake.

    python benchmarks/bench_stages.py

Prints the seconds per job of the in-process computation (synthetic and table excitation,
128 positions per mesh period) and the wall-clock time of the default study run from an
empty folder (which includes Snakemake's start and one Python start per job).
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))

from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml  # noqa: E402
from pipeline.stages.ste import compute_ste  # noqa: E402
from pipeline.stages.stiffness import compute_stiffness  # noqa: E402
from pipeline.study.cases import prepare_study  # noqa: E402
from pipeline.study.slices import ste_slice  # noqa: E402


def best_of(func, repeat: int = 20) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> int:
    from support import linear_table

    study = prepare_study(load_yaml(DEFAULT_CONFIG_PATH),
                              DEFAULT_CONFIG_PATH.parent)
    case = study.case("realistic")
    piece = ste_slice(case, "bevel", "955")
    seconds = best_of(lambda: compute_stiffness(compute_ste(piece)))
    print(f"synthetic ste + stiffness, one job in process: {seconds * 1e3:.2f} ms")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "t.csv"
        linear_table(path, 23, np.linspace(800.0, 4000.0, 9), points=256)
        table_piece = dict(piece, mesh_config={"excitation": {"method": "table",
                                                              "angle_span": "mesh_period"}})
        seconds = best_of(lambda: compute_stiffness(compute_ste(table_piece, str(path))))
        print(f"table (9 torques x 256 angles) ste + stiffness, one job: {seconds * 1e3:.2f} ms")
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"),
                        "--cores", "2", "--quiet"], cwd=folder, check=True,
                       capture_output=True)
        count = len(list(Path(folder, "results").rglob("*.nc")))
        print(f"default study from an empty folder, 2 cores: {time.perf_counter() - start:.1f} s "
              f"({count} result files)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
