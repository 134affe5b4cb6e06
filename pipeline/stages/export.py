"""Export of the bearing load lines (housing frame) per case, torque and speed.

Three files per speed, built from the merged spectra
(:func:`pipeline.signal.line_spectra.compute_spectra`; coincident lattice lines summed once):

**CSV** (UTF-8, ``,``-separated). Header comment lines ``# key: value`` (title, case, torque,
speed, status, conventions, units of each column, provenance), then one column-name row and
one row per (line, bearing, component), lines by increasing frequency::

    frequency_Hz,bearing,component,real,imag,magnitude,phase_deg,order_label,x_m,y_m,z_m

``real``/``imag``/``magnitude`` are the one-sided complex peak amplitude X [N for Fx Fy Fz,
N*m for Mx My Mz] of x(t) = Re Σ X exp(i 2π f t); ``phase_deg`` = arg X [deg] at t = 0;
``x_m y_m z_m`` the bearing centre in the housing frame [m]. Numbers are written with 17
significant digits (exact binary64 round trip). The 0 Hz line (``mean``) is included. At an
unstable speed the file has the header with ``status: UNSTABLE ...`` and no data rows.

**NetCDF** (:func:`pipeline.io.write_dataset`, stage ``export``): the speed slice (``speed``
kept as a length-1 dimension) of the bearing-load variables of the spectra, with units,
long names and the ``stable`` flag; written for unstable speeds too (values NaN, stable = 0).

**Nastran bulk data** (``.bdf``, include file for SOL 108/111; not written for an unstable
speed): :mod:`pipeline.exchange.nastran` (cards, ids and field format there).
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from pipeline import __version__, registry
from pipeline.canonical import number_label
from pipeline.exchange.nastran import NastranIds, write_nastran
from pipeline.io import read_dataset, write_dataset
from pipeline.signal.line_spectra import as_spectra, bearing_positions, speed_index

__all__ = [
    "CSV_COLUMNS",
    "csv_text",
    "export_case",
    "read_csv",
    "write_csv",
    "write_netcdf",
]

CSV_COLUMNS = ("frequency_Hz", "bearing", "component", "real", "imag", "magnitude",
               "phase_deg", "order_label", "x_m", "y_m", "z_m")


# --- helpers ----------------------------------------------------------------------------

def _rows(spectra: xr.Dataset, s: int, include_mean: bool = True):
    """(frequency, bearing index, component index, X) of the speed index ``s``."""
    f = spectra["frequency"].values[s]
    X = spectra["bearing_load"].transpose("speed", "bearing", "component", "line").values[s]
    labels = [str(v) for v in spectra["order_label"].values]
    order = np.argsort(f, kind="stable")
    out = []
    for li in order:
        if not include_mean and labels[li] == "mean":
            continue
        for b in range(X.shape[0]):
            for c in range(X.shape[1]):
                out.append((float(f[li]), b, c, complex(X[b, c, li]), labels[li]))
    return out


def _meta(spectra: xr.Dataset, s: int, case: str, torque: float | None) -> dict[str, str]:
    stable = bool(spectra["stable"].values[s])
    return {
        "case": case,
        "torque_N*m": "" if torque is None else f"{torque:.17g}",
        "speed_rpm": f"{float(spectra['speed'].values[s]):.17g}",
        "status": "stable" if stable else
        "UNSTABLE (parametric instability: no steady-state spectrum; no data rows)",
        "pipeline_version": __version__,
        "source_config_hash": str(spectra.attrs.get("source_config_hash", "")),
        "source_pipeline_version": str(spectra.attrs.get("source_pipeline_version", "")),
        "order_label_meshes": str(spectra.attrs.get("order_label_meshes", "")),
        "load_kind": registry.BLOCKED_FORCES,
    }


# --- CSV --------------------------------------------------------------------------------

def csv_text(
    spectra: xr.Dataset, speed: float, *, case: str = "", torque: float | None = None
) -> str:
    """CSV text of the bearing load lines at ``speed`` [rpm] (format: module docstring)."""
    spectra = as_spectra(spectra)
    s = speed_index(spectra, speed)
    meta = _meta(spectra, s, case, torque)
    buf = io.StringIO()
    buf.write("# title: bearing load lines (load of the shaft on the housing), housing frame\n")
    for key, value in meta.items():
        buf.write(f"# {key}: {value}\n")
    buf.write("# convention: x(t) = Re sum_l X_l exp(i 2 pi f_l t); X one-sided complex peak "
              "amplitude, phase at t = 0 (pinion angle 0); coincident lattice lines summed "
              "once; 0 Hz line = mean\n")
    buf.write("# units: frequency_Hz [Hz]; real, imag, magnitude [N for Fx Fy Fz, N*m for "
              "Mx My Mz]; phase_deg [deg]; x_m, y_m, z_m [m] bearing centre, housing frame; "
              "order_label [1] (fe1 = first mesh, see order_label_meshes)\n")
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    if bool(spectra["stable"].values[s]):
        pos = bearing_positions(spectra)
        bearings = [str(v) for v in spectra["bearing"].values]
        comps = [str(v) for v in spectra["component"].values]
        for f, b, c, X, label in _rows(spectra, s):
            writer.writerow([f"{f:.17g}", bearings[b], comps[c], f"{X.real:.17g}",
                             f"{X.imag:.17g}", f"{abs(X):.17g}",
                             f"{np.degrees(np.angle(X)):.17g}", label,
                             *(f"{v:.17g}" for v in pos[b])])
    return buf.getvalue()


def write_csv(spectra: xr.Dataset, path: str | Path, speed: float, *, case: str = "",
              torque: float | None = None) -> Path:
    """Write :func:`csv_text` to ``path`` (UTF-8)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(csv_text(spectra, speed, case=case, torque=torque), encoding="utf-8")
    return path


def read_csv(path: str | Path) -> tuple[dict[str, str], dict[str, np.ndarray]]:
    """Header (``# key: value``) and columns of a load CSV (numbers as float arrays)."""
    meta: dict[str, str] = {}
    lines = Path(path).read_text(encoding="utf-8").splitlines()
    body = []
    for line in lines:
        if line.startswith("# "):
            key, _, value = line[2:].partition(": ")
            meta[key] = value
        elif line.strip():
            body.append(line)
    reader = csv.reader(body)
    header = next(reader)
    if tuple(header) != CSV_COLUMNS:
        raise ValueError(f"unexpected CSV columns {header}")
    rows = list(reader)
    cols: dict[str, np.ndarray] = {}
    for j, name in enumerate(header):
        values = [r[j] for r in rows]
        if name in ("bearing", "component", "order_label"):
            cols[name] = np.array(values, dtype=object)
        else:
            cols[name] = np.array(values, dtype=float)
    return meta, cols


# --- NetCDF -----------------------------------------------------------------------------

_NC_VARS = ("frequency", "mesh_order", "shaft_order", "mesh_frequency", "line_multiplicity",
            "order_aliases",
            "stable", "bearing_position", "bearing_load", "bearing_load_magnitude",
            "bearing_load_phase", "bearing_load_level", "bearing_load_rms",
            "bearing_load_peak_to_peak")


def write_netcdf(spectra: xr.Dataset, path: str | Path, speed: float, *, case: str = "",
                 torque: float | None = None, config_slice=None, code: str = "") -> Path:
    """Write the bearing-load slice at ``speed`` through :func:`pipeline.io.write_dataset`.

    ``config_slice`` defaults to {case, torque, speed, source config hash}.
    """
    spectra = as_spectra(spectra)
    s = speed_index(spectra, speed)
    names = [n for n in _NC_VARS if n in spectra]
    ds = spectra[names].isel(speed=[s])
    ds = ds.drop_dims([d for d in ("cycle_fraction", "rank") if d in ds.dims])
    ds.attrs.update(_meta(spectra, s, case, torque))
    if config_slice is None:
        config_slice = {"case": case, "torque": torque, "speed": float(spectra["speed"][s]),
                        "source_config_hash": str(spectra.attrs.get("source_config_hash", ""))}
    return write_dataset(ds, path, stage="export", config_slice=config_slice,
                         code_fingerprint=code)


def export_case(
    response: xr.Dataset,
    folder: str | Path,
    *,
    case: str,
    torque: float,
    formats: Sequence[str] = ("csv", "nc", "bdf"),
    ids: NastranIds = NastranIds(),  # noqa: B008
    config_slice=None,
    code: str = "",
) -> list[dict[str, str]]:
    """Write every speed of one case and torque; returns (and writes) the manifest.

    Files ``{folder}/{case}_T{torque}_n{speed}rpm.{csv,nc,bdf}`` and
    ``{folder}/{case}_T{torque}_manifest.csv`` (torque and speed labels as in the result paths,
    :func:`pipeline.canonical.number_label`; columns speed_rpm, status, csv, nc, bdf; the bdf
    entry of an unstable speed reads ``not written: UNSTABLE``).
    """
    spectra = as_spectra(response)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    manifest = []
    for s, speed in enumerate(np.asarray(spectra["speed"].values, float)):
        stem = f"{case}_T{number_label(torque)}_n{number_label(speed)}rpm"
        stable = bool(spectra["stable"].values[s])
        row = {"speed_rpm": f"{speed:.17g}", "status": "stable" if stable else "UNSTABLE",
               "csv": "", "nc": "", "bdf": ""}
        if "csv" in formats:
            row["csv"] = write_csv(spectra, folder / f"{stem}.csv", speed, case=case,
                                   torque=torque).name
        if "nc" in formats:
            row["nc"] = write_netcdf(spectra, folder / f"{stem}.nc", speed, case=case,
                                     torque=torque, config_slice=config_slice, code=code).name
        if "bdf" in formats:
            row["bdf"] = (write_nastran(spectra, folder / f"{stem}.bdf", speed, case=case,
                                        torque=torque, ids=ids).name if stable
                          else "not written: UNSTABLE")
        manifest.append(row)
    with open(folder / f"{case}_T{number_label(torque)}_manifest.csv", "w", newline="",
              encoding="utf-8") as fh:
        fh.write(f"# case: {case}\n# torque_N*m: {torque:.17g}\n# pipeline_version: "
                 f"{__version__}\n# config: {json.dumps(config_slice, sort_keys=True)}\n")
        writer = csv.DictWriter(fh, fieldnames=list(manifest[0]) if manifest else ["speed_rpm"],
                                lineterminator="\n")
        writer.writeheader()
        writer.writerows(manifest)
    return manifest


def main(argv: Sequence[str] | None = None) -> int:
    """Export every speed of one response (or spectra) file: CSV, NetCDF and Nastran."""
    p = argparse.ArgumentParser(description=main.__doc__)
    p.add_argument("dataset")
    p.add_argument("--case", required=True)
    p.add_argument("--torque", type=float, required=True, help="input torque [N*m]")
    p.add_argument("--output", required=True, help="folder")
    p.add_argument("--formats", default="csv,nc,bdf")
    p.add_argument("--code", default="", help="fingerprint of the stage's code")
    a = p.parse_args(argv)
    manifest = export_case(read_dataset(a.dataset), a.output, case=a.case, torque=a.torque,
                           formats=tuple(a.formats.split(",")), code=a.code)
    bad = [m["speed_rpm"] for m in manifest if m["status"] != "stable"]
    if bad:
        print(f"unstable speeds (no valid spectrum, no Nastran deck): {', '.join(bad)} rpm",
              file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
