"""Nastran bulk data of the bearing load lines (housing frame) of one speed block.

Built from :class:`pipeline.exchange.load_lines.LoadLines` (the exported speeds of a block,
round-off lines left out, ASCII order labels); :func:`pipeline.stages.export.export_case`
writes one deck per block beside the CSV and NetCDF files.

**Deck** (``.bdf``, include file for SOL 108/111; ASCII). Each bearing is a ``GRID`` at its
housing coordinates (basic system = housing frame, CP = CD blank; ids from
:class:`NastranIds` or ``grid_ids``; connect them to the housing model, e.g. by RBE3, or pass
the ids of existing grids and ``write_grids=False``). **One load set per speed and line**:
set k (k = 0, 1, ... over the stable speeds, increasing, and their exported lines by
increasing frequency) is

- ``DLOAD`` ``dload + k`` (S = 1.0) summing two ``RLOAD1``: ``rload + 2k`` (EXCITEID =
  ``darea + 2k``, TC = the unit table, TD blank) and ``rload + 2k + 1`` (EXCITEID =
  ``darea + 2k + 1``, TC blank, TD = the unit table), DELAY = DPHASE blank, TYPE 0 = load;
- ``DAREA`` ``darea + 2k``: (grid, component 1–6 = Fx Fy Fz Mx My Mz, A = Re X) of each
  exported entry with Re X ≠ 0; ``DAREA`` ``darea + 2k + 1``: A = Im X likewise (a part
  that is zero for every entry has neither DAREA nor RLOAD1);
- ``FREQ`` ``freq + k``: the line frequency.

One ``TABLED1`` ``table`` (the unit table) is 1.0 from 0 Hz to twice the highest line
frequency, so P(f) = A [C(f) + i D(f)] = Re X + i Im X = X exactly at the line (and the
constant table gives no interpolation to mind). Case control: one ``SUBCASE`` per set with
``DLOAD = dload + k`` and ``FREQUENCY = freq + k`` (listed in the comment before each set,
with its speed, order label and frequency). The 0 Hz mean load is static and left out by
default (``include_mean``); unstable speeds have no set (listed in the header).

Format: strict fixed field, 80 columns, no tabs, automatic continuations (field 10 blank,
continuation lines start with ``+`` in small field and ``*`` in large field). Cards with only
integers and the exact reals 1.0 (``RLOAD1``, ``DLOAD``) are small field (8 characters);
cards carrying measured reals (``GRID*``, ``DAREA*``, ``TABLED1*``, ``FREQ*``) are large
field (16 characters: one blank and ``d.dddddddddE±XX`` right-justified, 9–10 significant
digits: relative rounding ≤ 5e-9; small fields of 8 characters would give only 5–6 digits).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from pipeline import __version__, registry
from pipeline.canonical import speed_label
from pipeline.exchange.load_lines import LoadLines, load_lines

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
    """A load deck was requested with no stable speed (no steady state to write)."""


@dataclass(frozen=True)
class NastranIds:
    """Identification numbers of the Nastran cards (load set k = 0, 1, ...; bearing j).

    dload : DLOAD sid = dload + k; freq : FREQ sid = freq + k; rload : RLOAD1 sids
    rload + 2k (real part), rload + 2k + 1 (imaginary part); darea : DAREA sids darea + 2k,
    darea + 2k + 1; table : the unit TABLED1; grid : GRID id = grid + j.
    """

    dload: int = 1000001
    freq: int = 1000001
    rload: int = 2000001
    darea: int = 3000001
    table: int = 4000001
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


def check_ids(ids: NastranIds, n_bearing: int, n_sets: int) -> None:
    """ValueError if the id ranges of :class:`NastranIds` overlap for ``n_bearing`` bearings
    and ``n_sets`` load sets (the DLOAD, RLOAD1, DAREA, TABLED1 and GRID ranges are kept
    disjoint, which is stricter than Nastran's distinct ids within a card family; FREQ ids
    are their own family) or exceed 8 digits."""
    ranges = {"dload": (ids.dload, ids.dload + n_sets),
              "rload": (ids.rload, ids.rload + 2 * n_sets),
              "darea": (ids.darea, ids.darea + 2 * n_sets), "table": (ids.table, ids.table + 1),
              "grid": (ids.grid, ids.grid + n_bearing)}
    spans = sorted(ranges.values())
    for (_, a1), (b0, _) in zip(spans, spans[1:], strict=False):
        if b0 < a1:
            raise ValueError(f"Nastran id ranges overlap: {ranges}")
    if min(v[0] for v in ranges.values()) < 1 or ids.freq < 1:
        raise ValueError("Nastran ids must be positive")
    if max(max(v[1] for v in ranges.values()), ids.freq + n_sets) > 10 ** 8:
        raise ValueError("Nastran ids must have at most 8 digits")


def _pairs(card: str, sid: int, entries: list[tuple[int, int, float]]) -> list[str]:
    """Large-field cards ``card`` of set ``sid`` with two (grid, component, value) triples
    each (DAREA: SID P1 C1 A1 P2 C2 A2)."""
    out = []
    for i in range(0, len(entries), 2):
        fields: list = [sid]
        for grid, comp, value in entries[i:i + 2]:
            fields += [grid, comp, float(value)]
        out += large_field_card(card, fields)
    return out


def nastran_bulk(
    lines: LoadLines | xr.Dataset,
    speeds="all",
    *,
    case: str = "",
    torque: float | None = None,
    ids: NastranIds = NastranIds(),  # noqa: B008
    include_mean: bool = False,
    grid_ids: Mapping[str, int] | None = None,
    write_grids: bool = True,
) -> str:
    """Nastran bulk data of the bearing loads (format: module docstring) of
    :class:`~pipeline.exchange.load_lines.LoadLines`, or of the speeds ``speeds`` (list of
    rpm or ``"all"``) of a spectra or response dataset.

    Raises
    ------
    UnstableSpeedError
        No stable speed among the exported ones: there is no steady-state load to write.
    """
    if not isinstance(lines, LoadLines):
        lines = load_lines(lines, speeds)
    if not lines.stable.any():
        raise UnstableSpeedError("no stable speed to export: parametrically unstable speeds "
                                 f"{', '.join(speed_label(v) for v in lines.speeds)} rpm "
                                 "have no steady-state load spectrum")
    use = lines.exported & ~(lines.line_is_mean()[None, None, None, :] & (not include_mean))
    sets = [(s, li) for s in range(lines.speeds.size) for li in range(len(lines.labels))
            if use[s, ..., li].any()]
    if not sets:
        raise ValueError("no load line to write")
    check_ids(ids, len(lines.bearings), len(sets))
    torque_text = "" if torque is None else f"{torque:.12g}"
    unstable = [speed_label(v) for v, ok in zip(lines.speeds, lines.stable, strict=True)
                if not ok]
    out = ["$ gearbox-noise bearing load lines, frequency response load input",
           "$ load of the shaft on the housing, housing frame = basic system",
           "$ blocked forces: rigid housing (bearing outer rings fixed), K_B q + C_B dq/dt",
           f"$ case {case}  torque {torque_text} N*m",
           f"$ speeds {', '.join(speed_label(v) for v in lines.speeds)} rpm"[:80],
           f"$ unstable speeds (no load set) {', '.join(unstable) or 'none'} rpm"[:80],
           f"$ pipeline {__version__}, source config hash:",
           f"$ {lines.source_config_hash}"[:80],
           "$ one load set per speed and line: P = A (C + i D) = Re X + i Im X = X",
           "$ X one-sided complex peak amplitude, x(t) = Re X exp(i w t)",
           "$ units: N (components 1-3), N*m (4-6), m (GRID), Hz (FREQ)",
           f"$ case control: SUBCASE k: DLOAD = {ids.dload}+k-1  FREQUENCY = {ids.freq}+k-1",
           "$ " + lines.label_meshes[:76]]
    gid = {}
    for j, b in enumerate(lines.bearings):
        gid[b] = int(grid_ids[b]) if grid_ids is not None else ids.grid + j
        out.append(f"$ bearing {b} -> GRID {gid[b]}"[:80])
        if write_grids:
            out += large_field_card("GRID", [gid[b], None, *map(float, lines.positions[j])])
    f_top = 2.0 * max(float(np.nanmax(lines.frequency[lines.stable])), 0.5)
    out.append("$ unit table: C(f) = D(f) = 1.0 from 0 Hz to twice the highest line")
    out += large_field_card("TABLED1", [ids.table, "LINEAR", "LINEAR", None, None, None, None,
                                        None, 0.0, 1.0, f_top, 1.0, "ENDT"])
    comp_no = {c: registry.COMPONENTS.index(c) + 1 for c in lines.components}
    for k, (s, li) in enumerate(sets):
        f = float(lines.frequency[s, li])
        out.append(f"$ load set {k + 1}: speed {speed_label(lines.speeds[s])} rpm, line "
                   f"{lines.labels[li]}, {f:.10g} Hz"[:80])
        out.append(f"$   SUBCASE {k + 1}: DLOAD = {ids.dload + k}  FREQUENCY = {ids.freq + k}")
        parts = []
        for p, part in enumerate((np.real, np.imag)):
            entries = [(gid[b], comp_no[c], float(part(lines.loads[s, j, ci, li])))
                       for j, b in enumerate(lines.bearings)
                       for ci, c in enumerate(lines.components) if use[s, j, ci, li]]
            entries = [e for e in entries if e[2] != 0.0]
            if not entries:
                continue
            rid, did = ids.rload + 2 * k + p, ids.darea + 2 * k + p
            tables = [ids.table, None] if p == 0 else [None, ids.table]
            out += small_field_card("RLOAD1", [rid, did, None, None, *tables, 0])
            out += _pairs("DAREA", did, entries)
            parts += [1.0, rid]
        out += small_field_card("DLOAD", [ids.dload + k, 1.0, *parts])
        out += large_field_card("FREQ", [ids.freq + k, f])
    out = [line.encode("ascii", "replace").decode()[:80] if line.startswith("$") else line
           for line in out]
    for line in out:
        if len(line) > 80 or "\t" in line or not line.isascii():
            raise AssertionError(f"bad Nastran line {line!r}")
    return "\n".join(out) + "\n"


def write_nastran(lines: LoadLines | xr.Dataset, path: str | Path, speeds="all",
                  **kwargs) -> Path:
    """Write :func:`nastran_bulk` to ``path`` (ASCII)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(nastran_bulk(lines, speeds, **kwargs), encoding="ascii")
    return path
