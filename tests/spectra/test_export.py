"""Tests of pipeline.stages.export and pipeline.exchange.nastran: CSV round trip, Nastran bulk
data read back by an independent strict fixed-field reader, NetCDF with units, unstable speeds
flagged."""

from __future__ import annotations

import re

import numpy as np
import pytest

from pipeline.exchange.nastran import (
    NastranIds,
    UnstableSpeedError,
    check_ids,
    format_large_real,
    nastran_bulk,
)
from pipeline.io import check_metadata, read_dataset
from pipeline.signal.line_spectra import compute_spectra
from pipeline.stages.export import CSV_COLUMNS, export_case, read_csv, write_csv

from .helpers import make_response

# --- independent strict fixed-field Nastran reader --------------------------------------

_INT = re.compile(r"^[+-]?\d+$")
_REAL = re.compile(r"^[+-]?(\d+\.\d*|\.\d+)([EeDd]?[+-]?\d+)?$")


def _value(text: str):
    """A Nastran field: blank → None, integer, real (must contain '.'; exponent with or
    without E, e.g. 1.5-3), or a character string starting with a letter."""
    t = text.strip()
    if t == "":
        return None
    if " " in t:
        raise ValueError(f"embedded blank in field {text!r}")
    if _INT.match(t):
        return int(t)
    if _REAL.match(t):
        m = re.match(r"^([+-]?(?:\d+\.\d*|\.\d+))(?:[EeDd]?([+-]?\d+))?$", t)
        mant, exp = m.group(1), m.group(2)
        return float(mant) * 10.0 ** int(exp) if exp else float(mant)
    if t[0].isalpha():
        return t
    raise ValueError(f"bad field {text!r}")


def read_bulk(text: str) -> list[tuple[str, list]]:
    """Cards (name, fields 2..n) of strict fixed-field bulk data: 80 columns, ASCII, no tabs,
    small field (8 × 8 characters after an 8-character name) or large field (``NAME*``,
    4 × 16 characters); continuation lines begin with ``+`` (small) or ``*`` (large)."""
    cards: list[tuple[str, list]] = []
    for raw in text.splitlines():
        if raw.startswith("$") or not raw.strip():
            continue
        if len(raw) > 80 or "\t" in raw or not raw.isascii():
            raise ValueError(f"not strict fixed field: {raw!r}")
        line = raw.ljust(80)
        head = line[:8].strip()
        large = head.endswith("*")
        if large:
            fields = [_value(line[8 + 16 * k: 24 + 16 * k]) for k in range(4)]
        else:
            fields = [_value(line[8 + 8 * k: 16 + 8 * k]) for k in range(8)]
        if line[72:80].strip():
            raise ValueError("explicit continuation markers are not expected")
        if head in ("+", "*"):
            if not cards or (head == "*") != cards[-1][2]:
                raise ValueError(f"continuation of the wrong format: {raw!r}")
            cards[-1][1].extend(fields)
        else:
            cards.append((head.rstrip("*"), fields, large))
    return [(name, fields) for name, fields, _ in cards]


def loads_from_bulk(text: str):
    """{(grid, component 1-6): {frequency: complex}}, grid coordinates, frequency list."""
    cards = read_bulk(text)
    by = {}
    for name, f in cards:
        by.setdefault(name, []).append(f)
    grids = {f[0]: (f[2], f[3], f[4]) for f in by.get("GRID", [])}
    darea = {f[0]: (f[1], f[2], f[3]) for f in by["DAREA"]}
    tables = {}
    for f in by["TABLED1"]:
        assert f[1:3] == ["LINEAR", "LINEAR"]
        data = f[8:]
        end = data.index("ENDT")
        pts = data[:end]
        tables[f[0]] = (np.array(pts[0::2], float), np.array(pts[1::2], float))
    rload = {f[0]: f for f in by["RLOAD1"]}
    (dl,) = by["DLOAD"]
    (freq,) = by["FREQ"]
    freqs = [v for v in freq[1:] if v is not None]
    out = {}
    items = [v for v in dl[2:] if v is not None]
    scale = dl[1]
    for si, lid in zip(items[0::2], items[1::2], strict=True):
        _, excite, delay, dphase, tc, td, typ = rload[lid][:7]
        assert delay is None and dphase is None and typ in (0, None)
        grid, comp, a = darea[excite]
        xc, c = tables[tc]
        xd, d = tables[td]
        vals = {}
        for fr in freqs:
            vals[fr] = scale * si * a * (np.interp(fr, xc, c) + 1j * np.interp(fr, xd, d))
        out[(grid, comp)] = vals
    return out, grids, freqs


def test_nastran_cards_read_back_give_the_complex_loads():
    """Reference: an independent strict fixed-field reader (above) evaluating
    P(f) = S·Si·A·[C(f) + i D(f)] (RLOAD1 with DELAY = DPHASE = 0) at every FREQ frequency.
    Tolerance: relative 1e-8 of |X| per load (large field, 9–10 significant digits, rounding
    ≤ 5e-9 per part), frequencies and GRID coordinates relative 5e-9."""
    r = make_response()
    s = compute_spectra(r)
    speed = 2000.0
    text = nastran_bulk(s, speed, case="c", torque=10.0)
    loads, grids, freqs = loads_from_bulk(text)
    i = 1
    f = s["frequency"].values[i]
    dyn = np.flatnonzero(s["order_label"].values != "mean")
    assert len(freqs) == dyn.size
    assert np.allclose(np.sort(freqs), np.sort(f[dyn]), rtol=5e-9, atol=0)
    pos = s["bearing_position"].values
    comps = list(s["component"].values)
    for j, b in enumerate(s["bearing"].values):
        gid = 900001 + j
        assert np.allclose(grids[gid], pos[j], rtol=5e-9, atol=1e-300)
        for c, comp in enumerate(comps):
            vals = loads[(gid, comps.index(comp) + 1)]
            for li in dyn:
                fr = min(vals, key=lambda x, li=li: abs(x - f[li]))
                X = s["bearing_load"].values[i, j, c, li]
                assert abs(vals[fr] - X) <= 1e-8 * abs(X), (b, comp, li)
    assert len(loads) == 6 * s.sizes["bearing"]


def test_strict_reader_rejects_malformed_bulk():
    """Reference: the fixed-field rules the reader enforces (so that the test above can
    fail): a tab, an 81-column line and a real without a decimal point are refused."""
    with pytest.raises(ValueError):
        read_bulk("DAREA\t2001    900001  1       1.0")
    with pytest.raises(ValueError):
        read_bulk("DAREA   2001    900001  1       1.0" + " " * 50)
    with pytest.raises(ValueError):
        read_bulk("DAREA   2001    900001  1       1E0")


def test_large_field_reals_precision():
    """Reference: binary64 values; each formatted field is 16 characters, parses back by the
    strict reader and has relative error ≤ 5e-9 (9–10 significant digits)."""
    rng = np.random.default_rng(1)
    x = rng.normal(size=200) * 10.0 ** rng.integers(-30, 30, size=200)
    for v in list(x) + [0.0, 1.0, -1e-99, 1e120]:
        text = format_large_real(v)
        assert len(text) == 16 and text[0] == " "
        back = _value(text)
        assert abs(back - v) <= 5e-9 * abs(v)


def test_csv_round_trip(tmp_path):
    """Reference: the merged spectra themselves; the CSV written with 17 significant digits
    must give back the same complex loads, frequencies and positions exactly (binary64
    round trip), with the documented columns and unit header."""
    s = compute_spectra(make_response())
    path = write_csv(s, tmp_path / "a.csv", 3000.0, case="c1", torque=250.0)
    meta, cols = read_csv(path)
    assert meta["status"] == "stable" and meta["speed_rpm"] == "3000"
    assert meta["case"] == "c1" and meta["torque_N*m"] == "250"
    assert "N*m for Mx My Mz" in meta["units"]
    assert tuple(cols) == CSV_COLUMNS
    i = 2
    bearings = list(s["bearing"].values)
    comps = list(s["component"].values)
    n = s.sizes["line"] * len(bearings) * len(comps)
    assert cols["real"].size == n
    for k in range(n):
        j, c = bearings.index(cols["bearing"][k]), comps.index(cols["component"][k])
        li = list(s["order_label"].values).index(cols["order_label"][k])
        X = s["bearing_load"].values[i, j, c, li]
        assert complex(cols["real"][k], cols["imag"][k]) == X
        assert cols["frequency_Hz"][k] == s["frequency"].values[i, li]
        assert cols["magnitude"][k] == abs(X)
        assert cols["phase_deg"][k] == pytest.approx(np.degrees(np.angle(X)), abs=1e-12)
        assert tuple(cols[a][k] for a in ("x_m", "y_m", "z_m")) == tuple(
            s["bearing_position"].values[j])
    assert np.all(np.diff(cols["frequency_Hz"]) >= 0)


def test_export_case_flags_unstable_speeds(tmp_path):
    """Reference: docs/solvers.md §6 — unstable speeds flagged, not silently reported: the CSV says
    UNSTABLE and has no rows, no Nastran deck is written (nastran_bulk raises), the NetCDF
    carries stable = 0 with NaN loads; stable speeds get all three files with units."""
    r = make_response(stable=[1, 0, 1])
    manifest = export_case(r, tmp_path, case="c1", torque=100.0)
    assert [m["status"] for m in manifest] == ["stable", "UNSTABLE", "stable"]
    assert manifest[1]["bdf"] == "not written: UNSTABLE"
    assert not (tmp_path / "c1_T100_n2000rpm.bdf").exists()
    assert (tmp_path / "c1_T100_n1000rpm.bdf").exists()
    meta, cols = read_csv(tmp_path / "c1_T100_n2000rpm.csv")
    assert meta["status"].startswith("UNSTABLE") and cols["real"].size == 0
    with pytest.raises(UnstableSpeedError):
        nastran_bulk(compute_spectra(r), 2000.0)
    bad = read_dataset(tmp_path / "c1_T100_n2000rpm.nc")
    assert int(bad["stable"].values[0]) == 0
    assert np.all(np.isnan(bad["bearing_load_magnitude"].values))
    good = read_dataset(tmp_path / "c1_T100_n3000rpm.nc")
    check_metadata(good)
    assert good.attrs["stage"] == "export" and good.attrs["status"] == "stable"
    assert good["bearing_load"].dtype.kind == "c"
    assert (tmp_path / "c1_T100_manifest.csv").read_text().count("UNSTABLE") == 2


def test_nastran_id_ranges_checked():
    """Reference: the id scheme of NastranIds (k = 6 j + c): defaults are disjoint for 100
    bearings; overlapping DAREA/TABLED1 ranges or a DLOAD id among the RLOAD1 ids refused."""
    check_ids(NastranIds(), 100)
    with pytest.raises(ValueError):
        check_ids(NastranIds(darea=3001), 3)
    with pytest.raises(ValueError):
        check_ids(NastranIds(dload=1005), 3)


def test_export_command_line(tmp_path):
    """Reference: export_case — the command line writes the same manifest (three speeds,
    the unstable one without a deck)."""
    from pipeline.io import write_dataset
    from pipeline.stages.export import main

    r = make_response(stable=[1, 1, 0])
    src = write_dataset(r, tmp_path / "resp.nc", stage="response", config_slice={})
    assert main([str(src), "--case", "c2", "--torque", "50", "--output",
                 str(tmp_path / "out")]) == 0
    text = (tmp_path / "out" / "c2_T50_manifest.csv").read_text()
    assert text.count(".bdf") == 2 and "not written: UNSTABLE" in text


def test_file_labels_keep_distinct_speeds_apart():
    """Closed form: the speed and torque labels of the export file names read back to the
    same float, so that close speeds of a fine sweep never share a file (``{:g}`` gave
    ``5700.01`` for both 5700.01 and 5700.0125 rpm, and ``1.23457e+06`` for 1234567 N·m)."""
    from pipeline.canonical import number_label

    assert number_label(5700.01) != number_label(5700.0125)
    for value in (5700.0125, 1234567.0, 955.0, 512.5, 0.1):
        assert float(number_label(value)) == value
    assert number_label(1234567.0) == "1234567" and number_label(955.0) == "955"
