"""Bytes of results per (case, torque, speed), stage by stage.

    python benchmarks/bench_sizes.py                 # run a one-case study, then measure it
    python benchmarks/bench_sizes.py --results DIR   # measure an existing folder holding results/

Without ``--results`` it writes the default study reduced to one case (``realistic``) and one
torque (955 N*m), with the default speed blocks (116 speeds) and every other setting at its
default, into a temporary folder (or ``--folder``), runs the workflow there with Snakemake on
2 cores, and measures its ``results/``. The figure per speed is the stage's bytes divided by
the number of (case, torque, speed) points of the study: the per-speed stages (response,
spectra, export) scale with it, the per-(case, torque) stages (ste, stiffness, model, basis,
modes and their figures) are shared by the speeds of a torque, the report by the study.
Logs are not counted.

Measured 2026-12-20 when the default blocks held 30 speeds (kB per (case, torque, speed)): ste
2.6, stiffness 9.6, model 16.5, basis 21.8, modes 27.3, response 54.7, spectra 8.7, export 23.6,
report 91.1; total 255.7 (353.2 before the response file derived ``bearing_load_elastic`` on
read, 98.5 kB, and the spectra file left its merged lines to the response file, 62.3 kB). The
response is nearly all ``bearing_load`` (about 44 kB per speed: 85 complex lines × 8 bearings ×
6 components, the 27 % exact zeros compressing to nearly nothing and the rest close to random
doubles; lzma of its nonzero entries alone gives 41.7 kB), so no lossless setting takes it much
lower. """

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]

#: the budget of issue #13: bytes per (case, torque, speed) across all stages
BUDGET_KB = 100.0


def one_case_study() -> dict:
    """The default study with one case and one torque (default speed blocks)."""
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text(encoding="utf-8"))
    cfg["cases"] = {"realistic": cfg["cases"]["realistic"]}
    cfg["operating"]["torques"] = [955.0]
    return cfg


def speed_points(results: Path) -> int:
    """Number of (case, torque, speed) points: the speeds of every spectra file."""
    import xarray as xr

    count = 0
    for path in results.glob("*/spectra/T*/*.nc"):
        with xr.open_dataset(path) as ds:
            count += ds.sizes["speed"]
    return count


def stage_bytes(results: Path) -> dict[str, tuple[int, int]]:
    """(files, bytes) of every stage folder of ``results`` (``results/{case}/{stage}/...``,
    ``results/report``), logs left out."""
    out: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    for path in results.rglob("*"):
        if not path.is_file() or path.name.startswith("."):
            continue
        parts = path.relative_to(results).parts
        if parts[0] == "report":
            stage = "report"
        elif len(parts) > 2 and parts[1] != "logs":
            stage = parts[1]
        else:
            continue
        out[stage][0] += 1
        out[stage][1] += path.stat().st_size
    return {k: (v[0], v[1]) for k, v in out.items()}


def table(results: Path) -> str:
    """Text table: stage, files, kB, kB per (case, torque, speed)."""
    points = speed_points(results)
    sizes = stage_bytes(results)
    order = ["ste", "stiffness", "model", "basis", "modes", "response", "spectra", "export",
             "report"]
    lines = [f"results: {results}  ({points} (case, torque, speed) points)",
             f"{'stage':<10}{'files':>7}{'kB':>12}{'kB per speed':>15}"]
    total = 0
    for stage in order + sorted(set(sizes) - set(order)):
        if stage not in sizes:
            continue
        files, size = sizes[stage]
        total += size
        lines.append(f"{stage:<10}{files:>7}{size / 1e3:>12.1f}{size / 1e3 / points:>15.2f}")
    lines.append(f"{'total':<10}{sum(v[0] for v in sizes.values()):>7}{total / 1e3:>12.1f}"
                 f"{total / 1e3 / points:>15.2f}   (budget {BUDGET_KB:g} kB per speed)")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", help="folder holding results/ (measure only)")
    parser.add_argument("--folder", help="run folder (default: a temporary one)")
    args = parser.parse_args(argv)
    if args.results:
        print(table(Path(args.results) / "results"))
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(args.folder or tmp)
        folder.mkdir(parents=True, exist_ok=True)
        study = folder / "study.yaml"
        study.write_text(yaml.safe_dump(one_case_study(), sort_keys=False), encoding="utf-8")
        subprocess.run([sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"),
                        "--cores", "2", "--quiet", "--configfile", str(study)],
                       cwd=folder, check=True, capture_output=True)
        print(table(folder / "results"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
