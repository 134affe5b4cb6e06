"""Nastran bulk data of the bearing load lines (housing frame) at one speed.

Built from the merged spectra (:func:`pipeline.signal.line_spectra.compute_spectra`; a
response dataset is turned into its spectra first); :func:`pipeline.stages.export.export_case`
writes
one deck per stable speed beside the CSV and NetCDF files.

**Deck** (``.bdf``, include file for SOL 108/111; ASCII; not written for an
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

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from pipeline import __version__, registry
from pipeline.signal.line_spectra import as_spectra, bearing_positions, speed_index
from pipeline.signal.lines import ascii_label

__all__ = [
    "NastranIds",
    "UnstableSpeedError",
    "check_ids",
    "format_large_real",
    "format_small_field",
    "large_field_card",
    "nastran_bulk",
    "small_field_card",
    "write_nastran",
]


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
    spectra = as_spectra(spectra)
    s = speed_index(spectra, speed)
    if not bool(spectra["stable"].values[s]):
        raise UnstableSpeedError(f"speed {speed:g} rpm is parametrically unstable: no "
                                 "steady-state load spectrum exists")
    bearings = [str(v) for v in spectra["bearing"].values]
    comps = [str(v) for v in spectra["component"].values]
    check_ids(ids, len(bearings))
    pos = bearing_positions(spectra)
    f_all = spectra["frequency"].values[s]
    labels = [str(v) for v in spectra["order_label"].values]
    X = spectra["bearing_load"].transpose("speed", "bearing", "component", "line").values[s]
    lines = [li for li in np.argsort(f_all, kind="stable")
             if include_mean or labels[li] != "mean"]
    if not lines:
        raise ValueError("no load line to write")
    freqs = [float(f_all[li]) for li in lines]
    torque_text = "" if torque is None else f"{torque:.17g}"
    speed_text = f"{float(spectra['speed'].values[s]):.17g}"
    source_hash = str(spectra.attrs.get("source_config_hash", ""))
    meshes = str(spectra.attrs.get("order_label_meshes", ""))
    out = ["$ gearbox-noise bearing load lines, frequency response load input",
           "$ load of the shaft on the housing, housing frame = basic system",
           "$ blocked forces: rigid housing (bearing outer rings fixed), K_B q + C_B dq/dt",
           f"$ case {case}  torque {torque_text} N*m  speed {speed_text} rpm",
           f"$ pipeline {__version__}, source config hash:",
           f"$ {source_hash}"[:80],
           "$ P(f) = C(f) + i D(f) = X (one-sided complex peak, x(t) = Re X exp(i w t))",
           "$ units: N (components 1-3), N*m (4-6), m (GRID), Hz (FREQ)",
           f"$ case control: DLOAD = {ids.dload}  FREQUENCY = {ids.freq}",
           "$ " + ascii_label(meshes)[:76]]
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
