"""Benchmark of the spectra stage and the exports.

Run: ``python benchmarks/bench_spectra.py``. Prints the wall time [s] (best of 3) of
:func:`pipeline.signal.line_spectra.compute_spectra` on a two-mesh lattice response
(|k_m| ≤ 4, fe2/fe1 = 61/23, 6 bearings, 60 speeds) and of
:func:`pipeline.stages.export.export_case`
(CSV, NetCDF and Nastran for every speed) (targets < 2 s and < 10 s).
"""

from __future__ import annotations

import itertools
import tempfile
import time

import numpy as np
import xarray as xr

from pipeline.registry import COMPONENTS
from pipeline.signal.line_spectra import compute_spectra
from pipeline.stages.export import export_case


def response(n_speed: int = 60, harmonics: int = 4, n_bearing: int = 6) -> xr.Dataset:
    """Synthetic response-stage dataset (docs/conventions.md §5 form)."""
    rng = np.random.default_rng(0)
    ratio = 61 / 23
    pts = np.array([k for k in itertools.product(range(-harmonics, harmonics + 1), repeat=2)
                    if k[0] + ratio * k[1] >= -1e-12])
    speeds = np.linspace(500.0, 6000.0, n_speed)
    fe = np.stack([23 * speeds / 60, 23 * ratio * speeds / 60], axis=1)
    freq = fe @ pts.T
    freq[np.abs(freq) < 1e-9 * freq.max()] = 0.0
    shape = (n_speed, n_bearing, 6, pts.shape[0])
    load = rng.normal(size=shape) + 1j * rng.normal(size=shape)
    u = lambda units: {"units": units, "long_name": units}  # noqa: E731
    return xr.Dataset(
        {"frequency": (("speed", "line"), freq, u("Hz")),
         "mesh_order": (("line", "mesh"), pts, u("1")),
         "mesh_frequency": (("speed", "mesh"), fe, u("Hz")),
         "bearing_load": (("speed", "bearing", "component", "line"), load, u("N or N*m")),
         "bearing_position": (("bearing", "xyz"), rng.normal(size=(n_bearing, 3)), u("m")),
         "stable": (("speed",), np.ones(n_speed, np.int8), u("1"))},
        coords={"speed": ("speed", speeds, u("rpm")), "line": ("line", np.arange(pts.shape[0]),
                                                              u("1")),
                "mesh": ("mesh", ["m1", "m2"], u("1")),
                "bearing": ("bearing", [f"B{i}" for i in range(n_bearing)], u("1")),
                "component": ("component", list(COMPONENTS), u("1"))})


def _best(fn, repeat: int = 3) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    r = response()
    t_spec = _best(lambda: compute_spectra(r))
    s = compute_spectra(r)
    with tempfile.TemporaryDirectory() as tmp:
        t_exp = _best(lambda: export_case(s, tmp, case="bench", torque=100.0), repeat=1)
    print(f"compute_spectra ({r.sizes['line']} lattice lines -> {s.sizes['line']} lines, "
          f"60 speeds, 6 bearings, {s.sizes['cycle_fraction']} samples): {t_spec:.3f} s")
    print(f"export_case (CSV + NetCDF + Nastran, 60 speeds)                : {t_exp:.3f} s")


if __name__ == "__main__":
    main()
