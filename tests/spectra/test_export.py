"""Tests of pipeline.stages.export and pipeline.exchange.nastran: CSV round trip, Nastran bulk
data read back by an independent strict fixed-field reader, NetCDF with units, unstable speeds
flagged."""

from __future__ import annotations

import re

import numpy as np
import pytest

from pipeline.exchange.load_lines import load_lines
from pipeline.exchange.nastran import (
    NastranIds,
    UnstableSpeedError,
    check_ids,
    format_large_real,
    nastran_bulk,
)
from pipeline.io import check_metadata, read_dataset
from pipeline.signal.line_spectra import compute_spectra
from pipeline.signal.lines import ascii_label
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
    """Load sets of a deck: {set index k: (frequency, {(grid, component 1-6): complex})},
    grid coordinates. Each set is read the way Nastran combines it: the case control pairs
    DLOAD = dload + k with FREQUENCY = freq + k (the ids of the sets' comments), the DLOAD
    sums S·Si·P_i of its RLOAD1s, and each RLOAD1 gives P = A·[C(f) + i D(f)] on the DOFs of
    its DAREA set (DELAY = DPHASE = 0) at the set's FREQ frequency, C and D interpolated in
    their TABLED1 (blank table = 0)."""
    cards = read_bulk(text)
    by = {}
    for name, f in cards:
        by.setdefault(name, []).append(f)
    grids = {f[0]: (f[2], f[3], f[4]) for f in by.get("GRID", [])}
    darea: dict[int, list] = {}
    for f in by["DAREA"]:
        vals = [v for v in f[1:]]
        while vals and vals[-1] is None:
            vals.pop()
        assert len(vals) % 3 == 0
        darea.setdefault(f[0], []).extend(zip(vals[0::3], vals[1::3], vals[2::3], strict=True))
    tables = {}
    for f in by["TABLED1"]:
        assert f[1:3] == ["LINEAR", "LINEAR"]
        data = f[8:]
        pts = data[:data.index("ENDT")]
        tables[f[0]] = (np.array(pts[0::2], float), np.array(pts[1::2], float))
    rload = {f[0]: f for f in by["RLOAD1"]}
    freq = {f[0]: [v for v in f[1:] if v is not None] for f in by["FREQ"]}
    subcases = [tuple(int(v) for v in m.groups())
                for m in re.finditer(r"SUBCASE (\d+): DLOAD = (\d+)  FREQUENCY = (\d+)", text)]
    out = {}
    dloads = {f[0]: f for f in by["DLOAD"]}
    for k, dl_id, fr_id in subcases:
        (fr,) = freq[fr_id]
        dl = dloads[dl_id]
        items = [v for v in dl[2:] if v is not None]
        vals: dict = {}
        for si, lid in zip(items[0::2], items[1::2], strict=True):
            _, excite, delay, dphase, tc, td, typ = (rload[lid] + [None] * 7)[:7]
            assert delay is None and dphase is None and typ in (0, None)
            c = np.interp(fr, *tables[tc]) if tc else 0.0
            d = np.interp(fr, *tables[td]) if td else 0.0
            for grid, comp, a in darea[excite]:
                vals[(grid, comp)] = vals.get((grid, comp), 0.0) + dl[1] * si * a * (c + 1j * d)
        out[k] = (fr, vals)
    return out, grids


def test_nastran_cards_read_back_give_the_complex_loads():
    """Reference: an independent strict fixed-field reader (above) evaluating every load
    set (one per stable speed and line) as Nastran does, at its own FREQ frequency.
    Tolerance: relative 1e-8 of the largest |X| of the load (large field, 9–10 significant
    digits, rounding ≤ 5e-9 per part), frequencies and GRID coordinates relative 5e-9; every
    exported (speed, line, bearing, component) appears once, nothing else does."""
    r = make_response(stable=[1, 0, 1])
    s = compute_spectra(r)
    text = nastran_bulk(s, "all", case="c", torque=10.0)
    sets, grids = loads_from_bulk(text)
    lines = load_lines(s, "all")
    dyn = ~lines.line_is_mean()
    expected = [(i, li) for i in range(3) for li in range(len(lines.labels))
                if dyn[li] and lines.exported[i, ..., li].any()]
    assert len(sets) == len(expected) and all(i != 1 for i, _ in expected)
    pos = s["bearing_position"].values
    comps = list(s["component"].values)
    for j in range(s.sizes["bearing"]):
        assert np.allclose(grids[900001 + j], pos[j], rtol=5e-9, atol=1e-300)
    for k, (i, li) in enumerate(expected):
        fr, vals = sets[k + 1]
        assert fr == pytest.approx(lines.frequency[i, li], rel=5e-9)
        want = {(900001 + j, comps.index(c) + 1): complex(lines.loads[i, j, ci, li])
                for j in range(len(lines.bearings)) for ci, c in enumerate(lines.components)
                if lines.exported[i, j, ci, li]}
        assert set(vals) == set(want)
        big = max(abs(v) for v in want.values())
        for key, X in want.items():
            assert abs(vals[key] - X) <= 1e-8 * big, (k, key)


def test_roundoff_lines_are_not_exported(tmp_path):
    """Closed form: a line set to 1e-12 × the largest force line of its bearing, a force
    component that is round-off on every line (1e-13 × the bearing's force) and a component
    of exact zeros are not rows of the CSV nor entries of any Nastran load set
    (ROUNDOFF_RTOL = 1e-9); a line at 1e-6 × the largest stays."""
    r = make_response()
    s = compute_spectra(r)
    X = s["bearing_load"].values
    X[:, 0, 2, :] = 0.0                                   # B1 Fz: exact zeros
    big = np.abs(X[:, 1, :3, :]).max(axis=(-2, -1))
    X[:, 1, 0, 3] = 1e-12 * big                           # B2 Fx line 3: round-off
    X[:, 1, 0, 4] = 1e-6 * big                            # B2 Fx line 4: small, real
    X[:, 2, 1, :] *= 1e-13 * np.abs(X[:, 2, :3]).max() / np.abs(X[:, 2, 1]).max()  # B3 Fy
    s["bearing_load"] = (s["bearing_load"].dims, X, s["bearing_load"].attrs)
    meta, cols = read_csv(write_csv(s, tmp_path / "a.csv", "all"))
    label = lambda li: ascii_label(str(s["order_label"].values[li]))  # noqa: E731
    rows = set(zip(cols["bearing"], cols["component"], cols["order_label"], strict=True))
    assert not any(b == "B1" and c == "Fz" for b, c, _ in rows)
    assert ("B2", "Fx", label(3)) not in rows and ("B2", "Fx", label(4)) in rows
    assert not any(b == "B3" and c == "Fy" for b, c, _ in rows)
    assert cols["real"].size == 3 * (3 * 6 * s.sizes["line"] - 2 * s.sizes["line"] - 1)
    sets, _ = loads_from_bulk(nastran_bulk(s, "all"))
    assert not any((900001, 3) in vals or (900003, 2) in vals for _, vals in sets.values())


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
    """Reference: the merged spectra themselves; the CSV of every speed in one file, written
    with 12 significant digits, gives back the complex loads, frequencies and positions to
    relative 5e-12 (of the largest |X| of the signal for the parts), with the documented
    columns, unit header and the ASCII order labels."""
    s = compute_spectra(make_response())
    path = write_csv(s, tmp_path / "a.csv", "all", case="c1", torque=250.0)
    meta, cols = read_csv(path)
    assert meta["status"] == "stable" and meta["speeds_rpm"] == "1000 2000 3000"
    assert meta["case"] == "c1" and meta["torque_N*m"] == "250"
    assert "N*m for Mx My Mz" in meta["units"]
    assert tuple(cols) == CSV_COLUMNS
    bearings = list(s["bearing"].values)
    comps = list(s["component"].values)
    labels = [ascii_label(str(v)) for v in s["order_label"].values]
    assert all(v.isascii() for v in cols["order_label"])
    n = 3 * s.sizes["line"] * len(bearings) * len(comps)
    assert cols["real"].size == n
    speeds = list(s["speed"].values)
    for k in range(n):
        i = speeds.index(cols["speed_rpm"][k])
        j, c = bearings.index(cols["bearing"][k]), comps.index(cols["component"][k])
        li = labels.index(cols["order_label"][k])
        X = s["bearing_load"].values[i, j, c, li]
        big = np.abs(s["bearing_load"].values[i, j, c]).max()
        assert abs(complex(cols["real"][k], cols["imag"][k]) - X) <= 5e-12 * big
        assert cols["frequency_Hz"][k] == pytest.approx(s["frequency"].values[i, li],
                                                        rel=5e-12, abs=0)
        assert cols["magnitude"][k] == pytest.approx(abs(X), rel=5e-12)
        assert cols["phase_deg"][k] == pytest.approx(np.degrees(np.angle(X)), abs=1e-9)
        assert tuple(cols[a][k] for a in ("x_m", "y_m", "z_m")) == pytest.approx(tuple(
            s["bearing_position"].values[j]), rel=5e-12)
    assert np.all(np.diff(cols["speed_rpm"]) >= 0)


def test_csv_numbers_carry_no_float_noise():
    """Closed form: binary64 noise is not written (3100.0000000000668 → 3100, 0.1 + 0.2 →
    0.3), speeds of a linspace sweep keep 12 digits, negative zero is 0."""
    from pipeline.stages.export import number_text

    assert number_text(3100.0000000000668) == "3100"
    assert number_text(0.1 + 0.2) == "0.3"
    assert number_text(-0.0) == "0"
    assert number_text(2081.6326530612246) == "2081.63265306"
    assert float(number_text(1.23456789012e-11)) == 1.23456789012e-11


def test_order_labels_are_the_same_ascii_text_in_every_format(tmp_path):
    """Invariant: the CSV column, the NetCDF coordinate and the Nastran comments carry the
    same ASCII labels (ascii_label of the spectra's labels: '2*fe1', 'fe2-fe1'), no · or −."""
    s = compute_spectra(make_response())
    want = {ascii_label(str(v)) for v in s["order_label"].values}
    assert any("*" in v for v in want) and any("-" in v for v in want)
    files = export_case(s, tmp_path, case="c", torque=1.0, block="b")
    _, cols = read_csv(tmp_path / files["csv"])
    assert set(cols["order_label"]) == want
    nc = read_dataset(tmp_path / files["nc"])
    assert set(str(v) for v in nc["order_label"].values) == want
    text = (tmp_path / files["bdf"]).read_text()
    deck = set(re.findall(r"rpm, line (\S+), ", text))
    assert deck == want - {"mean"}
    assert text.isascii()


def test_export_case_flags_unstable_speeds(tmp_path):
    """Reference: docs/solvers.md §6 — unstable speeds flagged, not silently reported: one
    file per format for the block; the CSV lists the unstable speed and has no row of it,
    the deck has no load set of it (and nastran_bulk refuses a block with only unstable
    speeds), the NetCDF carries stable = 0 with NaN loads."""
    r = make_response(stable=[1, 0, 1])
    files = export_case(r, tmp_path, case="c1", torque=100.0, block="nominal")
    assert files == {"csv": "c1_T100_nominal.csv", "nc": "c1_T100_nominal.nc",
                     "bdf": "c1_T100_nominal.bdf"}
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(files.values())
    meta, cols = read_csv(tmp_path / files["csv"])
    assert meta["unstable_speeds_rpm"] == "2000" and 2000.0 not in set(cols["speed_rpm"])
    assert "speed 2000 rpm" not in (tmp_path / files["bdf"]).read_text()
    with pytest.raises(UnstableSpeedError):
        nastran_bulk(compute_spectra(r), [2000.0])
    nc = read_dataset(tmp_path / files["nc"])
    check_metadata(nc)
    assert nc["stable"].values.tolist() == [1, 0, 1]
    assert np.all(np.isnan(nc["bearing_force_real"].values[1]))
    assert nc.attrs["stage"] == "export" and "complex_encoding" not in nc.attrs


def test_export_selects_the_listed_speeds(tmp_path):
    """Invariant: export.speeds_rpm picks the block's speeds within 0.005 rpm of a listed
    value (its rounded label selects it), speeds of other blocks pick nothing, and a block
    without an exported speed writes no file."""
    r = make_response(speeds=(1000.0, 2081.6326530612246, 3000.0))
    files = export_case(r, tmp_path / "a", case="c", torque=1.0, block="b",
                        speeds=[2081.63, 5000.0])
    _, cols = read_csv(tmp_path / "a" / files["csv"])
    assert set(cols["speed_rpm"]) == {float("2081.63265306")}
    assert read_dataset(tmp_path / "a" / files["nc"]).sizes["speed"] == 1
    none = export_case(r, tmp_path / "b", case="c", torque=1.0, block="b", speeds=[5000.0])
    assert all(v.startswith("not written") for v in none.values())
    assert list((tmp_path / "b").iterdir()) == []


def _export_nc(tmp_path):
    s = compute_spectra(make_response(stable=[1, 0, 1]))
    files = export_case(s, tmp_path, case="c", torque=1.0, block="b", formats=("nc",))
    return s, tmp_path / files["nc"]


def test_export_netcdf_reads_as_plain_floats_without_complex_support(tmp_path):
    """Second method: netCDF4 with auto_complex off (what a reader without complex support
    sees) opens the export and reads every variable as plain floats, ints or strings (no
    compound type); forces [N] and moments [N*m] are apart, units UDUNITS-style, global
    Conventions = CF-1.8; real + i imag equals the merged loads to round-off (exactly)."""
    netCDF4 = pytest.importorskip("netCDF4")
    s, path = _export_nc(tmp_path)
    with netCDF4.Dataset(path) as nc:
        nc.set_auto_mask(False)
        assert nc.getncattr("Conventions") == "CF-1.8"
        assert not nc.cmptypes
        units = {}
        for name, var in nc.variables.items():
            values = var[:]
            assert var.dtype == str or np.dtype(var.dtype).kind in "fiu", name
            if var.dtype != str:
                assert np.asarray(values).dtype.kind in "fiu", name
            units[name] = var.getncattr("units")
        assert units["bearing_force_real"] == "N" and units["bearing_moment_imag"] == "N*m"
        assert units["frequency"] == "Hz" and units["speed"] == "rpm"
        assert not any(" or " in u for u in units.values())
        re_ = nc["bearing_force_real"][:]
        im = nc["bearing_force_imag"][:]
        line = nc["line"][:]
    X = s["bearing_load"].values[..., :3, :][..., line]
    got = re_ + 1j * im
    ok = [0, 2]
    assert np.array_equal(got[ok], X[ok])
    assert np.all(np.isnan(got[1]))


def test_export_netcdf_header_by_ncdump(tmp_path):
    """Second method: the netCDF-C tool ncdump (Debian netcdf-bin) reads the header: CF
    Conventions, double variables for the real and imaginary parts, no compound type."""
    import shutil
    import subprocess

    if shutil.which("ncdump") is None:
        pytest.skip("ncdump not installed (apt-get install -y netcdf-bin)")
    _, path = _export_nc(tmp_path)
    head = subprocess.run(["ncdump", "-h", str(path)], capture_output=True, text=True,
                          check=True).stdout
    assert ':Conventions = "CF-1.8"' in head
    assert "double bearing_force_real(speed, bearing, force_component, line)" in head
    assert "double bearing_moment_imag(speed, bearing, moment_component, line)" in head
    assert "compound" not in head and 'bearing_force_real:units = "N"' in head


def test_nastran_id_ranges_checked():
    """Reference: the id scheme of NastranIds (set k, bearing j): defaults are disjoint for
    100 bearings and 400 000 load sets; overlapping DAREA/TABLED1 ranges, a DLOAD range into
    the RLOAD1 ids and ids beyond 8 digits are refused."""
    check_ids(NastranIds(), 100, 400_000)
    with pytest.raises(ValueError):
        check_ids(NastranIds(darea=4000001), 3, 10)
    with pytest.raises(ValueError):
        check_ids(NastranIds(dload=2000005), 3, 10)
    with pytest.raises(ValueError):
        check_ids(NastranIds(), 3, 60_000_000)


def test_export_command_line(tmp_path):
    """Reference: export_case — the command line writes one file per format for the block
    (the unstable speed listed in the CSV header)."""
    from pipeline.io import write_dataset
    from pipeline.stages.export import main

    r = make_response(stable=[1, 1, 0])
    src = write_dataset(r, tmp_path / "resp.nc", stage="response", config_slice={})
    assert main([str(src), "--case", "c2", "--torque", "50", "--block", "nominal",
                 "--output", str(tmp_path / "out")]) == 0
    names = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert names == ["c2_T50_nominal.bdf", "c2_T50_nominal.csv", "c2_T50_nominal.nc"]
    meta, _ = read_csv(tmp_path / "out" / "c2_T50_nominal.csv")
    assert meta["unstable_speeds_rpm"] == "3000"


def test_speed_labels_are_rounded_and_stable():
    """Closed form: speed labels (comments, selections) are the speed rounded to 0.01 rpm,
    shortest form: 2081.6326530612246 → 2081.63, 6000.0 → 6000; torque labels of the file
    names read back to the same float (955 → '955', 512.5 → '512.5')."""
    from pipeline.canonical import number_label, speed_label

    assert speed_label(2081.6326530612246) == "2081.63" and speed_label(6000.0) == "6000"
    assert speed_label(5700.0125) == "5700.01" and speed_label(4278.999) == "4279"
    for value in (1234567.0, 955.0, 512.5, 0.1):
        assert float(number_label(value)) == value
    assert number_label(1234567.0) == "1234567" and number_label(955.0) == "955"


def test_export_netcdf_units_parse_with_udunits(tmp_path):
    """Second method: the UDUNITS-2 command-line tool (Debian udunits-bin) parses the units
    of every variable of the export NetCDF ('N or N*m' of the internal files does not)."""
    import shutil
    import subprocess

    if shutil.which("udunits2") is None:
        pytest.skip("udunits2 not installed (apt-get install -y udunits-bin)")
    _, path = _export_nc(tmp_path)
    nc = read_dataset(path)
    units = {str(v.attrs["units"]) for v in list(nc.data_vars.values()) + list(nc.coords.values())}
    assert {"N", "N*m", "Hz", "rpm", "m", "1"} <= units
    for unit in sorted(units):
        done = subprocess.run(["udunits2", "-H", unit, "-W", ""], capture_output=True)
        assert done.returncode == 0, unit
    bad = subprocess.run(["udunits2", "-H", "N or N*m", "-W", ""], capture_output=True)
    assert bad.returncode != 0


def test_export_command_line_from_a_spectra_file_takes_its_response(tmp_path):
    """Second method: from a spectra file (its lines left to the response file) with
    ``--response``, the command line writes the same CSV as from the response file itself
    (text equal); without ``--response`` it refuses (exit status 2)."""
    from pipeline.io import read_dataset, write_dataset
    from pipeline.signal.spectra_file import spectra_file
    from pipeline.stages.export import main

    src = write_dataset(make_response(stable=[1, 1, 0]), tmp_path / "resp.nc",
                        stage="response", config_slice={})
    r = read_dataset(src)
    spec = write_dataset(spectra_file(compute_spectra(r), r), tmp_path / "s.nc",
                         stage="spectra", config_slice={})
    common = ["--case", "c2", "--torque", "50", "--block", "nominal", "--formats", "csv"]
    assert main([str(src), *common, "--output", str(tmp_path / "a")]) == 0
    assert main([str(spec), "--response", str(src), *common,
                 "--output", str(tmp_path / "b")]) == 0
    text = [(tmp_path / d / "c2_T50_nominal.csv").read_text(encoding="utf-8").splitlines()
            for d in ("a", "b")]
    assert text[0] == text[1] and len(text[0]) > 50
    with pytest.raises(SystemExit) as stop:
        main([str(spec), *common, "--output", str(tmp_path / "c")])
    assert stop.value.code == 2
