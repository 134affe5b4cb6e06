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

**Nastran bulk data** (``.bdf``, include file for SOL 108/111; ASCII; not written for an
unstable speed). Each bearing is a ``GRID`` at its housing coordinates (basic system = housing
frame, CP = CD blank; ids from :class:`NastranIds` or ``grid_ids``; connect them to the housing
model, e.g. by RBE3, or pass the ids of existing grids and ``write_grids=False``). For each
bearing j and component c (1–6 = Fx Fy Fz Mx My Mz) one ``DAREA`` (A = 1.0), two
``TABLED1`` (real part C(f) and imaginary part D(f) of X at each line frequency) and one
``RLOAD1`` (TC = real table, TD = imaginary table, DELAY = DPHASE blank, TYPE 0 = load), so
that P(f) = A [C(f) + i D(f)] e^{i(θ − 2π f τ)} = X exactly at every line frequency (between
lines the tables interpolate linearly, which has no meaning: solve only at the ``FREQ``
frequencies). ``DLOAD`` sums every RLOAD1 with scale 1.0; ``FREQ`` lists the line
frequencies. Case control: ``DLOAD = ids.dload``, ``FREQUENCY = ids.freq``. The 0 Hz mean
load is static and is left out by default (``include_mean``). A table with a single line gets
a second point at f + max(1 Hz, 1 % f) with the same value (TABLED1 needs two points).

Format: strict fixed field, 80 columns, no tabs, automatic continuations (field 10 blank,
continuation lines start with ``+`` in small field and ``*`` in large field). Cards with only
integers and the exact reals 1.0 (``DAREA``, ``RLOAD1``, ``DLOAD``) are small field (8
characters); cards carrying measured reals (``GRID*``, ``TABLED1*``, ``FREQ*``) are large field
(16 characters: one blank and ``d.dddddddddE±XX`` right-justified, 9–10 significant digits:
relative rounding ≤ 5e-9; small fields of 8 characters would give only 5–6 digits).
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from pipeline import __version__, registry
from pipeline.canonical import number_label
from pipeline.io import read_dataset, write_dataset
from pipeline.signal.line_spectra import compute_spectra

__all__ = [
    "CSV_COLUMNS",
    "NastranIds",
    "UnstableSpeedError",
    "check_ids",
    "csv_text",
    "export_case",
    "format_large_real",
    "format_small_field",
    "large_field_card",
    "nastran_bulk",
    "read_csv",
    "small_field_card",
    "speed_index",
    "write_csv",
    "write_nastran",
    "write_netcdf",
]

CSV_COLUMNS = ("frequency_Hz", "bearing", "component", "real", "imag", "magnitude",
               "phase_deg", "order_label", "x_m", "y_m", "z_m")


class UnstableSpeedError(ValueError):
    """A load deck was requested at a parametrically unstable speed (no steady state)."""


@dataclass(frozen=True)
class NastranIds:
    """Identification numbers of the Nastran cards (bearing j, component c = 0..5, k = 6j+c).

    dload : DLOAD set id; freq : FREQ set id; rload : RLOAD1 sid = rload + k;
    darea : DAREA sid = darea + k; table : TABLED1 ids table + 2k (real), table + 2k + 1
    (imaginary); grid : GRID id = grid + j.
    """

    dload: int = 100
    freq: int = 101
    rload: int = 1001
    darea: int = 2001
    table: int = 3001
    grid: int = 900001


# --- helpers ----------------------------------------------------------------------------

def speed_index(spectra: xr.Dataset, speed: float) -> int:
    """Index of ``speed`` [rpm] (relative match 1e-9) in ``spectra``; KeyError otherwise."""
    sp = np.asarray(spectra["speed"].values, float)
    hit = np.flatnonzero(np.abs(sp - speed) <= 1e-9 * max(abs(speed), 1.0))
    if hit.size == 0:
        raise KeyError(f"speed {speed:g} rpm is not in the dataset ({sp.tolist()})")
    return int(hit[0])


def ascii_label(label: str) -> str:
    """Order label in ASCII (· → *, − → -), for Nastran comments."""
    return label.replace("\u00b7", "*").replace("\u2212", "-")


def _spectra(ds: xr.Dataset) -> xr.Dataset:
    return ds if "order_label" in ds.coords else compute_spectra(ds)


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


def _positions(spectra: xr.Dataset) -> np.ndarray:
    if "bearing_position" in spectra:
        return np.asarray(spectra["bearing_position"].values, float)
    return np.full((spectra.sizes["bearing"], 3), np.nan)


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
    spectra = _spectra(spectra)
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
        pos = _positions(spectra)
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
    spectra = _spectra(spectra)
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


# --- Nastran ----------------------------------------------------------------------------

def format_small_field(value: int | float | str | None) -> str:
    """One 8-character small field: int, str (≤ 8), None (blank) or a real that fits
    exactly in 8 characters (e.g. 1.0); ValueError otherwise."""
    if value is None:
        text = ""
    elif isinstance(value, str):
        text = value
    elif isinstance(value, (int, np.integer)):
        text = str(int(value))
    else:
        text = repr(float(value))
        if "e" in text or float(text) != float(value):
            raise ValueError(f"real {value!r} does not fit a small field exactly")
    if len(text) > 8 or " " in text:
        raise ValueError(f"{text!r} does not fit an 8-character field")
    return text.ljust(8)


def format_large_real(value: float) -> str:
    """A real in a 16-character field, right-justified in 15 characters after one blank,
    ``d.dddddddddE±XX`` with as many digits as fit (9 significant digits for a negative,
    10 for a positive value, |exponent| < 100: relative rounding ≤ 5e-9); 0 → ``0.0``."""
    x = float(value)
    if not np.isfinite(x):
        raise ValueError(f"cannot write {x!r} to a Nastran field")
    if x == 0.0:
        return "0.0".rjust(16)
    for digits in range(10, 0, -1):
        text = f"{x:.{digits}E}"
        if len(text) <= 15:
            return text.rjust(16)
    raise ValueError(f"cannot format {x!r} in 16 characters")


def _large_field(value) -> str:
    if value is None:
        return " " * 16
    if isinstance(value, str):
        if len(value) > 16 or " " in value:
            raise ValueError(f"{value!r} does not fit a 16-character field")
        return value.rjust(16)
    if isinstance(value, (int, np.integer)):
        return str(int(value)).rjust(16)
    return format_large_real(value)


def small_field_card(name: str, fields: Sequence) -> list[str]:
    """Physical lines of a small-field card: 8 fields per line, continuation ``+``."""
    out = []
    for i in range(0, max(len(fields), 1), 8):
        head = name if i == 0 else "+"
        line = head.ljust(8) + "".join(format_small_field(v) for v in fields[i:i + 8])
        out.append(line.rstrip())
    return out


def large_field_card(name: str, fields: Sequence) -> list[str]:
    """Physical lines of a large-field card (``NAME*``): 4 fields of 16 per line,
    continuation ``*``."""
    out = []
    for i in range(0, max(len(fields), 1), 4):
        head = (name + "*") if i == 0 else "*"
        line = head.ljust(8) + "".join(_large_field(v) for v in fields[i:i + 4])
        out.append(line.rstrip())
    return out


def check_ids(ids: NastranIds, n_bearing: int) -> None:
    """ValueError if the id ranges of :class:`NastranIds` overlap for ``n_bearing`` bearings
    (the RLOAD1, DAREA, TABLED1 and GRID ranges are kept disjoint, which is stricter than
    Nastran's distinct ids within a card family, and the DLOAD id must not be an RLOAD1 id)."""
    n = 6 * n_bearing
    ranges = {"rload": (ids.rload, ids.rload + n), "darea": (ids.darea, ids.darea + n),
              "table": (ids.table, ids.table + 2 * n), "grid": (ids.grid, ids.grid + n_bearing)}
    if ids.rload <= ids.dload < ids.rload + n:
        raise ValueError("the DLOAD id falls inside the RLOAD1 id range")
    spans = sorted(ranges.values())
    for (_, a1), (b0, _) in zip(spans, spans[1:], strict=False):
        if b0 < a1:
            raise ValueError(f"Nastran id ranges overlap: {ranges}")
    if min(v[0] for v in ranges.values()) < 1 or min(ids.dload, ids.freq) < 1:
        raise ValueError("Nastran ids must be positive")


def nastran_bulk(
    spectra: xr.Dataset,
    speed: float,
    *,
    case: str = "",
    torque: float | None = None,
    ids: NastranIds = NastranIds(),  # noqa: B008
    include_mean: bool = False,
    grid_ids: Mapping[str, int] | None = None,
    write_grids: bool = True,
) -> str:
    """Nastran bulk data of the bearing loads at ``speed`` [rpm] (format: module docstring).

    Raises
    ------
    UnstableSpeedError
        The speed is parametrically unstable: there is no steady-state load to write.
    """
    spectra = _spectra(spectra)
    s = speed_index(spectra, speed)
    if not bool(spectra["stable"].values[s]):
        raise UnstableSpeedError(f"speed {speed:g} rpm is parametrically unstable: no "
                                 "steady-state load spectrum exists")
    bearings = [str(v) for v in spectra["bearing"].values]
    comps = [str(v) for v in spectra["component"].values]
    check_ids(ids, len(bearings))
    pos = _positions(spectra)
    f_all = spectra["frequency"].values[s]
    labels = [str(v) for v in spectra["order_label"].values]
    X = spectra["bearing_load"].transpose("speed", "bearing", "component", "line").values[s]
    lines = [li for li in np.argsort(f_all, kind="stable")
             if include_mean or labels[li] != "mean"]
    if not lines:
        raise ValueError("no load line to write")
    freqs = [float(f_all[li]) for li in lines]
    meta = _meta(spectra, s, case, torque)
    out = ["$ gearbox-noise bearing load lines, frequency response load input",
           "$ load of the shaft on the housing, housing frame = basic system",
           "$ blocked forces: rigid housing (bearing outer rings fixed), K_B q + C_B dq/dt",
           f"$ case {case}  torque {meta['torque_N*m']} N*m  speed {meta['speed_rpm']} rpm",
           f"$ pipeline {__version__}, source config hash:",
           f"$ {meta['source_config_hash']}"[:80],
           "$ P(f) = C(f) + i D(f) = X (one-sided complex peak, x(t) = Re X exp(i w t))",
           "$ units: N (components 1-3), N*m (4-6), m (GRID), Hz (FREQ)",
           f"$ case control: DLOAD = {ids.dload}  FREQUENCY = {ids.freq}",
           "$ " + ascii_label(meta["order_label_meshes"])[:76]]
    for li in lines:
        out.append(f"$ line {float(f_all[li]):.10E} Hz  {ascii_label(labels[li])}"[:80])
    gid = {}
    for j, b in enumerate(bearings):
        gid[b] = int(grid_ids[b]) if grid_ids is not None else ids.grid + j
        out.append(f"$ bearing {b} -> GRID {gid[b]}"[:80])
        if write_grids:
            out += large_field_card("GRID", [gid[b], None, *map(float, pos[j])])
    dload = [1.0]
    for j, b in enumerate(bearings):
        for c, comp in enumerate(comps):
            k = 6 * j + registry.COMPONENTS.index(comp)
            re_tab, im_tab = ids.table + 2 * k, ids.table + 2 * k + 1
            vals = [complex(X[j, c, li]) for li in lines]
            xs = list(freqs)
            if len(xs) == 1:
                xs.append(xs[0] + max(1.0, 0.01 * xs[0]))
                vals.append(vals[0])
            out.append(f"$ bearing {b} {comp}")
            out += small_field_card("DAREA", [ids.darea + k, gid[b],
                                              registry.COMPONENTS.index(comp) + 1, 1.0])
            for tid, part in ((re_tab, [v.real for v in vals]), (im_tab, [v.imag for v in vals])):
                pts: list = []
                for x, y in zip(xs, part, strict=True):
                    pts += [x, float(y)]
                out += large_field_card("TABLED1", [tid, "LINEAR", "LINEAR", None,
                                                    None, None, None, None, *pts, "ENDT"])
            out += small_field_card("RLOAD1", [ids.rload + k, ids.darea + k, None, None,
                                               re_tab, im_tab, 0])
            dload += [1.0, ids.rload + k]
    out += small_field_card("DLOAD", [ids.dload, *dload])
    out += large_field_card("FREQ", [ids.freq, *freqs])
    out = [line.encode("ascii", "replace").decode()[:80] if line.startswith("$") else line
           for line in out]
    for line in out:
        if len(line) > 80 or "\t" in line or not line.isascii():
            raise AssertionError(f"bad Nastran line {line!r}")
    return "\n".join(out) + "\n"


def write_nastran(spectra: xr.Dataset, path: str | Path, speed: float, **kwargs) -> Path:
    """Write :func:`nastran_bulk` to ``path`` (ASCII)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(nastran_bulk(spectra, speed, **kwargs), encoding="ascii")
    return path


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
    spectra = _spectra(response)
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
