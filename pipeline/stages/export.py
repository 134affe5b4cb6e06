"""Export of the bearing load lines (housing frame) of one case, torque and speed block.

One file per format holds every exported speed of the block (``export.speeds_rpm``: a list
of rpm or ``all``; :func:`pipeline.signal.line_spectra.select_speeds`), all written from
:class:`pipeline.exchange.load_lines.LoadLines` (merged spectra, coincident lattice lines
summed once; ASCII order labels such as ``2*fe1``, ``fe2-fe1``; exact zeros and round-off
lines, |X| ≤ 1e-9 of the largest line of the bearing's force or moment, left out). Files
``{case}_T{torque}_{block}.{csv,nc,bdf}`` (torque label
:func:`pipeline.canonical.number_label`); none when the block has no exported speed.

**CSV** (UTF-8, ``,``-separated). Header comment lines ``# key: value`` (title, case, torque,
speeds, unstable speeds, conventions, units of each column, provenance), then one column-name
row and one row per (speed, line, bearing, component), speeds increasing, lines by
increasing frequency::

    speed_rpm,frequency_Hz,bearing,component,real,imag,magnitude,phase_deg,order_label,x_m,y_m,z_m

``real``/``imag``/``magnitude`` are the one-sided complex peak amplitude X [N for Fx Fy Fz,
N*m for Mx My Mz] of x(t) = Re Σ X exp(i 2π f t); ``phase_deg`` = arg X [deg] at t = 0;
``x_m y_m z_m`` the bearing centre in the housing frame [m]. Numbers have
:data:`SIGNIFICANT_DIGITS` (12) significant digits, so binary64 round-off does not show
(``3100.0000000000668`` is written ``3100``; relative rounding ≤ 5e-12). The 0 Hz line
(``mean``) is included. An unstable speed has no rows (listed in ``unstable_speeds_rpm``).

**NetCDF** (:func:`pipeline.io.write_dataset`, stage ``export``; for other tools: MATLAB
``ncread``, CF readers): global ``Conventions = CF-1.8``; no complex or compound type: the
loads are the plain float variables ``bearing_force_real``/``_imag`` [N] (speed, bearing,
force_component, line) and ``bearing_moment_real``/``_imag`` [N*m] (speed, bearing,
moment_component, line), with ``frequency`` [Hz] (speed, line), ``order_label`` (line),
``mesh_frequency`` [Hz], ``mesh_order`` [1], ``stable`` (speed) and ``bearing_position`` [m];
every unit UDUNITS-parseable. Entries that are not exported (round-off) are 0.0, lines no
signal exports are left out, an unstable speed is NaN with stable = 0.

**Nastran bulk data** (``.bdf``, include file for SOL 108/111; stable speeds only): one load
set per speed and line, :mod:`pipeline.exchange.nastran` (cards, ids and field format there).
"""

from __future__ import annotations

import argparse
import csv
import io
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from pipeline import __version__, registry
from pipeline.canonical import number_label, speed_label
from pipeline.cli import run_main
from pipeline.exchange.load_lines import ROUNDOFF_RTOL, LoadLines, load_lines
from pipeline.exchange.nastran import NastranIds, write_nastran
from pipeline.io import write_dataset
from pipeline.signal.spectra_file import read_line_dataset

__all__ = [
    "CSV_COLUMNS",
    "SIGNIFICANT_DIGITS",
    "csv_text",
    "export_case",
    "export_dataset",
    "number_text",
    "read_csv",
    "write_csv",
    "write_netcdf",
]

CSV_COLUMNS = ("speed_rpm", "frequency_Hz", "bearing", "component", "real", "imag",
               "magnitude", "phase_deg", "order_label", "x_m", "y_m", "z_m")

#: significant digits of the numbers in the CSV files (binary64 round-off stays hidden)
SIGNIFICANT_DIGITS = 12


def number_text(value: float) -> str:
    """A number with :data:`SIGNIFICANT_DIGITS` significant digits, shortest form (``%.12g``;
    ``-0`` written ``0``)."""
    return f"{float(value) + 0.0:.{SIGNIFICANT_DIGITS}g}"


def _meta(lines: LoadLines, case: str, torque: float | None) -> dict[str, str]:
    unstable = [speed_label(v) for v, ok in zip(lines.speeds, lines.stable, strict=True)
                if not ok]
    return {
        "case": case,
        "torque_N*m": "" if torque is None else number_text(torque),
        "speeds_rpm": " ".join(number_text(v) for v in lines.speeds),
        "unstable_speeds_rpm": " ".join(unstable) or "none",
        "status": "UNSTABLE speeds (parametric instability: no steady-state spectrum) have "
                  "no data rows" if unstable else "stable",
        "pipeline_version": __version__,
        "source_config_hash": lines.source_config_hash,
        "source_pipeline_version": lines.source_pipeline_version,
        "order_label_meshes": lines.label_meshes,
        "roundoff_rtol": f"{ROUNDOFF_RTOL:g} (entries at or below this fraction of the "
                         "largest line of the bearing's force, or moment, at that speed are "
                         "not rows)",
        "load_kind": registry.BLOCKED_FORCES,
    }


def _lines(spectra, speeds) -> LoadLines:
    return spectra if isinstance(spectra, LoadLines) else load_lines(spectra, speeds)


# --- CSV --------------------------------------------------------------------------------

def csv_text(spectra: xr.Dataset | LoadLines, speeds="all", *, case: str = "",
             torque: float | None = None) -> str:
    """CSV text of the bearing load lines at ``speeds`` (list of rpm or ``"all"``; format:
    module docstring)."""
    lines = _lines(spectra, speeds)
    buf = io.StringIO()
    buf.write("# title: bearing load lines (load of the shaft on the housing), housing frame\n")
    for key, value in _meta(lines, case, torque).items():
        buf.write(f"# {key}: {value}\n")
    buf.write("# convention: x(t) = Re sum_l X_l exp(i 2 pi f_l t); X one-sided complex peak "
              "amplitude, phase at t = 0 (pinion angle 0); coincident lattice lines summed "
              "once; 0 Hz line = mean\n")
    buf.write("# units: speed_rpm [rpm]; frequency_Hz [Hz]; real, imag, magnitude [N for Fx Fy "
              "Fz, N*m for Mx My Mz]; phase_deg [deg]; x_m, y_m, z_m [m] bearing centre, "
              "housing frame; order_label [1] (fe1 = first mesh, see order_label_meshes)\n")
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for s in range(lines.speeds.size):
        order = np.argsort(lines.frequency[s], kind="stable")
        for li in order:
            for b, bearing in enumerate(lines.bearings):
                for c, comp in enumerate(lines.components):
                    if not lines.exported[s, b, c, li]:
                        continue
                    X = complex(lines.loads[s, b, c, li])
                    writer.writerow([number_text(lines.speeds[s]),
                                     number_text(lines.frequency[s, li]), bearing, comp,
                                     number_text(X.real), number_text(X.imag),
                                     number_text(abs(X)), number_text(np.degrees(np.angle(X))),
                                     lines.labels[li],
                                     *(number_text(v) for v in lines.positions[b])])
    return buf.getvalue()


def write_csv(spectra: xr.Dataset | LoadLines, path: str | Path, speeds="all", *,
              case: str = "", torque: float | None = None) -> Path:
    """Write :func:`csv_text` to ``path`` (UTF-8)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(csv_text(spectra, speeds, case=case, torque=torque), encoding="utf-8")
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

def export_dataset(spectra: xr.Dataset | LoadLines, speeds="all", *, case: str = "",
                   torque: float | None = None) -> xr.Dataset:
    """The export NetCDF content (module docstring): plain float real and imaginary parts,
    forces [N] and moments [N*m] apart, CF-1.8 global attributes."""
    lines = _lines(spectra, speeds)
    used = lines.lines_used() | lines.line_is_mean()
    X = np.where(lines.exported, lines.loads, 0.0)[..., used]
    X[~lines.stable] = np.nan
    comps = list(lines.components)
    forces = [c for c in comps if c.startswith("F")]
    moments = [c for c in comps if c.startswith("M")]
    fi = [comps.index(c) for c in forces]
    mi = [comps.index(c) for c in moments]
    a = registry.attrs
    dims_f = ("speed", "bearing", "force_component", "line")
    dims_m = ("speed", "bearing", "moment_component", "line")
    data = {
        "frequency": (("speed", "line"), lines.frequency[:, used], a("frequency")),
        "stable": (("speed",), lines.stable.astype(np.int8), a("stable")),
        "bearing_position": (("bearing", "xyz"), lines.positions, a("bearing_position")),
        "bearing_force_real": (dims_f, X[:, :, fi].real, a("bearing_force_real")),
        "bearing_force_imag": (dims_f, X[:, :, fi].imag, a("bearing_force_imag")),
        "bearing_moment_real": (dims_m, X[:, :, mi].real, a("bearing_moment_real")),
        "bearing_moment_imag": (dims_m, X[:, :, mi].imag, a("bearing_moment_imag")),
    }
    coords = {
        "speed": ("speed", lines.speeds, a("speed")),
        "line": ("line", np.flatnonzero(used), a("line")),
        "order_label": ("line", np.array(lines.labels, dtype=object)[used], a("order_label")),
        "bearing": ("bearing", np.array(lines.bearings, dtype=object), a("bearing")),
        "force_component": ("force_component", np.array(forces, dtype=object),
                            a("force_component")),
        "moment_component": ("moment_component", np.array(moments, dtype=object),
                             a("moment_component")),
        "xyz": ("xyz", np.array(["x", "y", "z"], dtype=object), a("xyz")),
    }
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update({"Conventions": "CF-1.8",
                     **{k: v for k, v in _meta(lines, case, torque).items()},
                     "amplitude_convention": "x(t) = Re sum_l (real + i imag) exp(i 2 pi f_l t), "
                     "one-sided complex peak amplitudes, phase at t = 0; 0 Hz line = mean"})
    return ds


def write_netcdf(spectra: xr.Dataset | LoadLines, path: str | Path, speeds="all", *,
                 case: str = "", torque: float | None = None, config_slice=None,
                 code: str = "") -> Path:
    """Write :func:`export_dataset` through :func:`pipeline.io.write_dataset`.

    ``config_slice`` defaults to {case, torque, speeds, source config hash}.
    """
    lines = _lines(spectra, speeds)
    ds = export_dataset(lines, case=case, torque=torque)
    if config_slice is None:
        config_slice = {"case": case, "torque": torque, "speeds": lines.speeds.tolist(),
                        "source_config_hash": lines.source_config_hash}
    return write_dataset(ds, path, stage="export", config_slice=config_slice,
                         code_fingerprint=code)


def export_case(
    response: xr.Dataset,
    folder: str | Path,
    *,
    case: str,
    torque: float,
    block: str = "block",
    speeds="all",
    formats: Sequence[str] = ("csv", "nc", "bdf"),
    ids: NastranIds = NastranIds(),  # noqa: B008
    config_slice=None,
    code: str = "",
) -> dict[str, str]:
    """Write the exported ``speeds`` (list of rpm or ``"all"``) of one case, torque and speed
    block: ``{folder}/{case}_T{torque}_{block}.{csv,nc,bdf}``, one file per format (no file
    when no speed of the block is exported; no deck when none of them is stable). Returns
    {format: file name or why not written}."""
    lines = load_lines(response, speeds)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    if lines.speeds.size == 0:
        return {fmt: "not written: no exported speed in this block" for fmt in formats}
    stem = f"{case}_T{number_label(torque)}_{block}"
    out = {}
    if "csv" in formats:
        out["csv"] = write_csv(lines, folder / f"{stem}.csv", case=case, torque=torque).name
    if "nc" in formats:
        out["nc"] = write_netcdf(lines, folder / f"{stem}.nc", case=case, torque=torque,
                                 config_slice=config_slice, code=code).name
    if "bdf" in formats:
        out["bdf"] = (write_nastran(lines, folder / f"{stem}.bdf", case=case, torque=torque,
                                    ids=ids).name if lines.stable.any()
                      else "not written: every exported speed is UNSTABLE")
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Export the speeds of one response (or spectra) file: CSV, NetCDF and Nastran."""
    p = argparse.ArgumentParser(description=main.__doc__)
    p.add_argument("dataset")
    p.add_argument("--response", default=None,
                   help="the response file of a spectra-file dataset (its merged lines)")
    p.add_argument("--case", required=True)
    p.add_argument("--torque", type=float, required=True, help="input torque [N*m]")
    p.add_argument("--output", required=True, help="folder")
    p.add_argument("--block", default="block", help="speed block name (file names)")
    p.add_argument("--speeds", default="all", help="'all' or comma-separated rpm")
    p.add_argument("--formats", default="csv,nc,bdf")
    p.add_argument("--code", default="", help="fingerprint of the stage's code")
    a = p.parse_args(argv)
    speeds = "all" if a.speeds == "all" else [float(v) for v in a.speeds.split(",") if v]
    try:
        ds = read_line_dataset(a.dataset, a.response)
    except ValueError as err:
        p.error(str(err))
    files = export_case(ds, a.output, case=a.case, torque=a.torque,
                        block=a.block, speeds=speeds, formats=tuple(a.formats.split(",")),
                        code=a.code)
    for fmt, name in files.items():
        print(f"{fmt}: {name}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, "export"))
