"""Compare two results trees of the same study, variable by variable (issue #12's check that a
restructuring leaves the numbers alone).

Every NetCDF file present in both trees is opened with the pipeline's reader, and every data
variable and coordinate common to both is compared element by element, as
``xarray.testing.assert_allclose`` would: |new − ref| ≤ rtol (|ref| + floor), rtol
``--rtol`` (default 1e-9), floor ``--atol-scale`` (default 1e-9) times the variable's largest
magnitude, so that lines at round-off level (1e-10 to 1e-16 of the largest bearing load) count
as equal. The CSV exports are compared as numbers in the same way. Phase and level columns and
variables (``phase`` or ``level`` in the name) are skipped: they are the angle and the dB of
complex amplitudes that are compared themselves, and noise for round-off lines. Provenance
attributes (config slice, code fingerprint, version) are expected to differ and are not
compared. Variables or files present on one side only are listed, not failed, unless
``--strict``.

Usage::

    python benchmarks/compare_results.py REFERENCE/results NEW/results [--rtol 1e-9]

Prints one line per file with the worst relative difference and exits 1 when any common
variable differs beyond the tolerance.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from pipeline.io import read_dataset


def _worst(a: np.ndarray, b: np.ndarray, atol_scale: float) -> float:
    """Largest |a − b| / (|b| + floor) over the entries (0 for equal arrays)."""
    if a.shape != b.shape:
        return np.inf
    if a.dtype.kind in "OUS" or b.dtype.kind in "OUS":
        return 0.0 if np.array_equal(a, b) else np.inf
    a = np.asarray(a, dtype=complex if np.iscomplexobj(a) or np.iscomplexobj(b) else float)
    b = np.asarray(b, dtype=a.dtype)
    if a.size == 0:
        return 0.0
    finite = np.isfinite(a) & np.isfinite(b)
    if not np.array_equal(np.isfinite(a), np.isfinite(b)):
        return np.inf
    scale = float(np.abs(b[finite]).max(initial=0.0))
    floor = atol_scale * scale + 1e-300
    return float((np.abs(a[finite] - b[finite]) / (np.abs(b[finite]) + floor)).max(initial=0.0))


def compare_netcdf(new: Path, ref: Path, atol_scale: float) -> tuple[float, str, list[str]]:
    """(worst relative difference, its variable, variables on one side only)."""
    a, b = read_dataset(new), read_dataset(ref)
    names_a = set(a.variables)
    names_b = set(b.variables)
    worst, where = 0.0, ""
    for name in sorted(names_a & names_b):
        if "phase" in name or "level" in name:
            continue
        value = _worst(a[name].values, b[name].values, atol_scale)
        if value > worst:
            worst, where = value, name
    return worst, where, sorted(names_a ^ names_b)


def compare_csv(new: Path, ref: Path, atol_scale: float) -> tuple[float, str, list[str]]:
    """The same for a CSV export: text columns equal, numeric columns within tolerance."""
    def read(path):
        with path.open(encoding="utf-8") as handle:
            rows = [r for r in csv.reader(handle) if r and not r[0].startswith("#")]
        return rows[0], rows[1:]

    head_a, rows_a = read(new)
    head_b, rows_b = read(ref)
    if head_a != head_b or len(rows_a) != len(rows_b):
        return np.inf, "header or row count", []
    worst, where = 0.0, ""
    for j, name in enumerate(head_a):
        if "phase" in name or "level" in name:
            continue
        col_a = [r[j] for r in rows_a]
        col_b = [r[j] for r in rows_b]
        try:
            value = _worst(np.array(col_a, float), np.array(col_b, float), atol_scale)
        except ValueError:
            value = 0.0 if col_a == col_b else np.inf
        if value > worst:
            worst, where = value, name
    return worst, where, []


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("reference", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("--rtol", type=float, default=1e-9)
    parser.add_argument("--atol-scale", type=float, default=1e-9)
    parser.add_argument("--strict", action="store_true",
                        help="fail on files or variables present on one side only")
    args = parser.parse_args(argv)
    files_a = {p.relative_to(args.new) for p in args.new.rglob("*") if p.suffix in (".nc", ".csv")}
    files_b = {p.relative_to(args.reference) for p in args.reference.rglob("*")
               if p.suffix in (".nc", ".csv")}
    failed = False
    for rel in sorted(files_a & files_b):
        compare = compare_netcdf if rel.suffix == ".nc" else compare_csv
        worst, where, only = compare(args.new / rel, args.reference / rel, args.atol_scale)
        bad = worst > args.rtol or (args.strict and only)
        failed |= bool(bad)
        extra = f"; one side only: {', '.join(only)}" if only else ""
        print(f"{'DIFF' if bad else 'ok  '} {rel}: worst {worst:.2e} ({where or '-'}){extra}")
    for rel in sorted(files_a ^ files_b):
        side = "new" if rel in files_a else "reference"
        print(f"only in {side}: {rel}")
        failed |= args.strict
    print(f"{len(files_a & files_b)} files compared at rtol {args.rtol:g}: "
          f"{'DIFFERENCES' if failed else 'all equal'}")
    return 1 if failed else 0


if __name__ == "__main__":
    xr.set_options(keep_attrs=True)
    sys.exit(main())
