"""Synthetic response-stage datasets (docs/conventions.md §5 form) for the spectra/export tests."""

from __future__ import annotations

import itertools

import numpy as np
import xarray as xr

from pipeline.registry import COMPONENTS


def lattice_lines(harmonics: int, ratio: float) -> np.ndarray:
    """Orders (p, q) of the box |p|, |q| ≤ N with p + q·ratio ≥ 0 (two meshes), (n, 2)."""
    pts = [(p, q) for p, q in itertools.product(range(-harmonics, harmonics + 1), repeat=2)
           if p + q * ratio >= -1e-12]
    return np.array(pts, int)


def make_response(
    speeds=(1000.0, 2000.0, 3000.0),
    ratio: float = 1.5,
    harmonics: int = 2,
    stable=None,
    seed: int = 0,
    teeth1: int = 20,
) -> xr.Dataset:
    """Two meshes with fe2 = ratio·fe1, fe1 = teeth1·speed/60; random complex lines.

    With ratio = 1.5 the lattice points (2, 0), (−1, 2) collide (2·fe1 = 2·fe2 − fe1), and so
    on; the 0 Hz line is the origin only. The imaginary part of the origin is zero.
    """
    rng = np.random.default_rng(seed)
    speeds = np.asarray(speeds, float)
    orders = lattice_lines(harmonics, ratio)
    n_line = orders.shape[0]
    fe1 = teeth1 * speeds / 60.0
    fe = np.stack([fe1, ratio * fe1], axis=1)
    freq = fe @ orders.T.astype(float)
    freq[np.abs(freq) < 1e-9 * freq.max()] = 0.0
    bearings = ["B1", "B2", "B3"]
    shape = (speeds.size, len(bearings), 6, n_line)
    load = rng.normal(size=shape) * 100 + 1j * rng.normal(size=shape) * 100
    origin = np.all(orders == 0, axis=1)
    load[..., origin] = load[..., origin].real
    dte = (rng.normal(size=(speeds.size, 2, n_line))
           + 1j * rng.normal(size=(speeds.size, 2, n_line))) * 1e-6
    dte[..., origin] = dte[..., origin].real
    mforce = (rng.normal(size=(speeds.size, 2, n_line))
              + 1j * rng.normal(size=(speeds.size, 2, n_line))) * 1e3
    mforce[..., origin] = mforce[..., origin].real
    if stable is None:
        stable = np.ones(speeds.size, np.int8)
    u = lambda units, name: {"units": units, "long_name": name}  # noqa: E731
    return xr.Dataset(
        {
            "frequency": (("speed", "line"), freq, u("Hz", "frequency of the spectral line")),
            "mesh_order": (("line", "mesh"), orders, u("1", "mesh order")),
            "mesh_frequency": (("speed", "mesh"), fe, u("Hz", "mesh frequency")),
            "bearing_load": (("speed", "bearing", "component", "line"), load,
                             u("N or N*m", "bearing load")),
            "dynamic_transmission_error": (("speed", "mesh", "line"), dte, u("m", "DTE")),
            "mesh_force": (("speed", "mesh", "line"), mforce, u("N", "mesh force")),
            "bearing_position": (("bearing", "xyz"),
                                 np.array([[0.0, 0.0, 0.0], [0.1234567891, -0.05, 0.2],
                                           [-1.5e-3, 0.3, 12.345678912]]),
                                 u("m", "bearing position")),
            "stable": (("speed",), np.asarray(stable, np.int8), u("1", "stable")),
        },
        coords={
            "speed": ("speed", speeds, u("rpm", "input shaft speed")),
            "line": ("line", np.arange(n_line), u("1", "line")),
            "mesh": ("mesh", ["stage1", "stage2"], u("1", "mesh")),
            "bearing": ("bearing", bearings, u("1", "bearing")),
            "component": ("component", list(COMPONENTS), u("1", "component")),
        },
        attrs={"config_hash": "abc123", "pipeline_version": "0.1.0"},
    )
