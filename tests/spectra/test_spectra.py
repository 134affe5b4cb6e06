"""Tests of the line spectra (pipeline.signal.lines, pipeline.signal.line_spectra) and of the
spectra stage: line merging, levels, labels, time histories, flags, units."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pipeline.io import check_metadata, read_dataset, write_dataset
from pipeline.signal.line_spectra import (
    compute_spectra,
    dominant_lines_table,
    format_dominant_table,
    order_tracks,
)
from pipeline.signal.lines import (
    base_frequency,
    choose_window,
    group_coincident_lines,
    level_db,
    line_rms,
    order_label,
    phase_deg,
)

from .helpers import make_response


def _direct(X, f, t):
    """Independent synthesis Σ |X| cos(2π f t + arg X) over the raw (unmerged) lines."""
    out = np.zeros_like(t)
    for amp, freq in zip(X, f, strict=True):
        out += abs(amp) * np.cos(2 * np.pi * freq * t + math.atan2(amp.imag, amp.real))
    return out


def test_time_history_matches_direct_synthesis():
    """Reference: direct synthesis of the *unmerged* lattice lines, x(t) = Σ|X|cos(2πft+φ)
    (docs/conventions.md §2), at the reconstructed times. Tolerance 1e-9 relative to max|x|."""
    r = make_response()
    s = compute_spectra(r)
    for i in range(r.sizes["speed"]):
        t = s["time"].values[i]
        for b in ("B1", "B3"):
            for c in ("Fx", "My"):
                X = r["bearing_load"].sel(bearing=b, component=c).values[i]
                ref = _direct(X, r["frequency"].values[i], t)
                got = s["bearing_load_time"].sel(bearing=b, component=c).values[i]
                assert np.max(np.abs(got - ref)) <= 1e-9 * np.max(np.abs(ref))
        X = r["mesh_force"].values[i, 1]
        ref = _direct(X, r["frequency"].values[i], t)
        got = s["mesh_force_time"].values[i, 1]
        assert np.max(np.abs(got - ref)) <= 1e-9 * np.max(np.abs(ref))


def test_window_is_one_common_period_and_rms_matches():
    """Reference: hand gcd — fe1 = 20·n/60, fe2 = 1.5·fe1, so f0 = fe1/2 and T = 2/fe1;
    periodicity x(t + T) = x(t) by direct synthesis (1e-9) and the sampled mean square over
    the period equals Σ|X|²/2 + X0² (Parseval, 1e-12 relative)."""
    r = make_response()
    s = compute_spectra(r)
    fe1 = 20 * r["speed"].values / 60
    assert np.allclose(s["period"].values, 2 / fe1, rtol=1e-12)
    assert np.all(s["period_is_exact"].values == 1)
    assert np.allclose(s["base_frequency"].values, fe1 / 2, rtol=1e-12)
    i = 1
    X = r["bearing_load"].sel(bearing="B2", component="Fz").values[i]
    f = r["frequency"].values[i]
    t = s["time"].values[i]
    T = float(s["period"][i])
    assert np.max(np.abs(_direct(X, f, t + T) - _direct(X, f, t))) <= 1e-9 * np.abs(X).sum()
    hist = s["bearing_load_time"].sel(bearing="B2", component="Fz").values[i]
    rms = float(s["bearing_load_rms"].sel(bearing="B2", component="Fz")[i])
    assert np.sqrt(np.mean(hist**2)) == pytest.approx(rms, rel=1e-12)
    p2p = float(s["bearing_load_peak_to_peak"].sel(bearing="B2", component="Fz")[i])
    assert p2p == pytest.approx(hist.max() - hist.min(), rel=1e-15)


def test_base_frequency_hand_cases():
    """Reference: hand arithmetic. Lines fe1 and fe2 = 61/23·fe1 → f0 = fe1/23 (exact,
    1e-12), also when one period needs 4 096 samples (f_max/f0 = 336, 4 per cycle suffice);
    lines 2 and 3 Hz → 1 Hz; √2 ratio → not commensurate (None) and the long window
    min(1/Δf_min, max_samples/(samples_per_cycle f_max)) flagged inexact."""
    fe1 = 100.0
    assert base_frequency(np.array([fe1, 61 / 23 * fe1, 0.0]), fe1) == pytest.approx(
        fe1 / 23, rel=1e-12)
    assert base_frequency(np.array([2.0, 3.0]), 2.0) == pytest.approx(1.0, rel=1e-12)
    assert base_frequency(np.array([1.0, math.sqrt(2)]), 1.0, max_denominator=1000) is None
    lines = np.array([fe1, 61 / 23 * fe1, 4 * fe1 + 4 * 61 / 23 * fe1])
    window, n, exact = choose_window(lines, fe1, max_samples=4096, samples_per_cycle=16)
    assert exact and n == 4096 and window == pytest.approx(23 / fe1, rel=1e-12)
    window, n, exact = choose_window(np.array([1.0, math.pi]), 1.0, max_samples=4096,
                                     samples_per_cycle=16)
    assert not exact and n == 4096
    assert window == pytest.approx(min(1 / 1.0, 4096 / (16 * math.pi)), rel=1e-12)


def test_levels_and_phases_by_hand():
    """Reference: hand computation. X = 10 N at 100 Hz: RMS 10/√2, L = 20 − 10·log10 2 =
    16.989700043360188 dB re 1 N; the 0 Hz line of 10 N is 20 dB; 1 N·m peak −3.0103 dB;
    zero → −inf. Phases: −i → −90°, −1 → 180°, 1+i → 45°. Tolerance 1e-12 dB / deg."""
    L = level_db(np.array([10.0, 10.0, 1.0, 0.0]), np.array([100.0, 0.0, 5.0, 5.0]))
    assert L[0] == pytest.approx(16.989700043360188, abs=1e-12)
    assert L[1] == pytest.approx(20.0, abs=1e-12)
    assert L[2] == pytest.approx(-3.010299956639812, abs=1e-12)
    assert L[3] == -np.inf
    assert line_rms(np.array([2j]), np.array([1.0]))[0] == pytest.approx(math.sqrt(2))
    assert phase_deg(np.array([-1j, -1.0, 1 + 1j])) == pytest.approx([-90.0, 180.0, 45.0])
    r = make_response()
    s = compute_spectra(r)
    X = complex(s["bearing_load"].values[0, 0, 3, 4])
    f = float(s["frequency"].values[0, 4])
    assert f > 0
    hand = 20 * math.log10(abs(X) / math.sqrt(2))
    assert float(s["bearing_load_level"].values[0, 0, 3, 4]) == pytest.approx(hand, abs=1e-12)
    assert s["bearing_load_level"].attrs["units"] == "dB"


def test_order_labels_by_hand():
    """Reference: the label grammar of docs/conventions.md §4 (positive terms first, U+00B7 dot,
    U+2212 minus); exact string equality."""
    cases = {(2, 0): "2·fe1", (-1, 1): "fe2−fe1", (1, 2): "fe1+2·fe2", (0, 0): "mean",
             (0, 1): "fe2", (2, -1): "2·fe1−fe2", (1, 0, -2): "fe1−2·fe3", (3, 1, 1):
             "3·fe1+fe2+fe3"}
    for k, text in cases.items():
        assert order_label(k) == text
    s = compute_spectra(make_response())
    assert s.attrs["order_label_meshes"] == "fe1 = stage1; fe2 = stage2"
    labels = list(s["order_label"].values)
    assert labels[0] == "mean" and len(set(labels)) == len(labels)


def test_coincident_lattice_lines_summed_exactly_once():
    """Reference: exact integer arithmetic. With fe2 = 1.5·fe1 the lattice point (p, q) has
    frequency (2p + 3q)·fe1/2, so points of equal 2p + 3q collide (e.g. (2, 0) and (−1, 2)).
    Each merged amplitude must equal the hand sum over its colliding points (1e-12), every
    lattice point is used once, and the line count is the number of distinct 2p + 3q ≥ 0."""
    r = make_response(harmonics=2)
    s = compute_spectra(r)
    orders = r["mesh_order"].values
    key = 2 * orders[:, 0] + 3 * orders[:, 1]
    distinct = np.unique(key)
    assert s.sizes["line"] == distinct.size
    assert any(np.sum(key == k) > 1 for k in distinct)
    fe1 = r["mesh_frequency"].values[:, 0]
    X = r["bearing_load"].values
    for li in range(s.sizes["line"]):
        k = int(round(2 * s["frequency"].values[0, li] / fe1[0]))
        members = np.flatnonzero(key == k)
        assert int(s["line_multiplicity"][li]) == members.size
        hand = X[..., members].sum(axis=-1)
        got = s["bearing_load"].values[..., li]
        assert np.allclose(got, hand, rtol=1e-12, atol=1e-12)
        assert np.allclose(s["frequency"].values[:, li], k * fe1 / 2, rtol=1e-12)
    assert np.allclose(s["bearing_load"].values.sum(-1), X.sum(-1), rtol=1e-12)
    alias = dict(zip(s["order_label"].values, s["order_aliases"].values, strict=True))
    assert alias["2·fe1"] == "2·fe1 = 2·fe2−fe1"


def test_partial_coincidence_is_refused():
    """Reference: design rule (module docstring) — a pair of lines coincident at one speed
    only cannot share a line axis: ValueError. Lines 0 and 1 coincide at speed 0 only. The
    tolerance is relative (1e-9): 1e-12 apart merges, 1e-7 apart does not, and 1e-8 Hz
    beside a 1e4 Hz line is the 0 Hz line."""
    f = np.array([[10.0, 10.0, 20.0], [10.0, 11.0, 20.0]])
    with pytest.raises(ValueError, match="some speeds only"):
        group_coincident_lines(f)
    groups = group_coincident_lines(np.array([[10.0, 10.0 * (1 + 1e-12), 20.0]]))
    assert [g.tolist() for g in groups] == [[0, 1], [2]]
    groups = group_coincident_lines(np.array([[1e4, 1e4 * (1 + 1e-7), 0.0, 1e-8]]))
    assert [g.tolist() for g in groups] == [[2, 3], [0], [1]]


def test_dominant_lines_and_tracks():
    """Reference: numpy argsort of the merged magnitudes (mean line excluded); the order
    track of a label equals the magnitude column of that label (exact)."""
    s = compute_spectra(make_response(), n_dominant=3)
    mag = s["bearing_load_magnitude"].values[0, 1, 2]
    mag_dyn = np.where(s["order_label"].values == "mean", -np.inf, mag)
    assert s["bearing_load_dominant_line"].values[0, 1, 2].tolist() == \
        np.argsort(-mag_dyn)[:3].tolist()
    rows = dominant_lines_table(s, 1000.0)
    first = [r for r in rows if r["bearing"] == "B2" and r["component"] == "Fz"][0]
    assert first["rank"] == 1 and first["magnitude"] == pytest.approx(mag_dyn.max())
    text = format_dominant_table(rows)
    assert f"{first['magnitude']:15.5g}" in text and "[dB]" in text
    assert "UNSTABLE" in format_dominant_table(
        dominant_lines_table(compute_spectra(make_response(stable=[0, 1, 1])), 1000.0))
    tr = order_tracks(s, ["fe1", "2·fe2"])
    li = list(s["order_label"].values).index("fe1")
    assert np.array_equal(tr.sel(order_label="fe1").values,
                          s["bearing_load_magnitude"].values[..., li])


def test_unstable_speeds_are_flagged_not_reported():
    """Reference: docs/solvers.md §6, docs/conventions.md §4 — stable = 0 must never give a valid
    spectrum: every derived value at that speed is NaN (index −1), stable is carried, the attribute
    lists it, and the dominant-line table says UNSTABLE; stable speeds stay finite."""
    s = compute_spectra(make_response(stable=[1, 0, 1]))
    assert s["stable"].values.tolist() == [1, 0, 1]
    assert s.attrs["unstable_speeds_rpm"] == "2000"
    for name in ("bearing_load_magnitude", "bearing_load_level", "bearing_load_phase",
                 "bearing_load_time", "bearing_load_rms", "bearing_load_peak_to_peak",
                 "mesh_force_time", "dynamic_transmission_error_magnitude"):
        v = s[name].values
        assert np.all(np.isnan(v[1])), name
        assert np.all(np.isfinite(v[[0, 2]])), name
    assert np.all(np.isnan(s["bearing_load"].values[1]))
    assert np.all(s["bearing_load_dominant_line"].values[1] == -1)
    rows = dominant_lines_table(s, 2000.0)
    assert rows and all(r["status"] == "UNSTABLE" for r in rows)


def test_units_on_every_output_variable(tmp_path):
    """Reference: pipeline.io.check_metadata (units and long_name on every variable and
    coordinate; registered names with registry units) and a NetCDF round trip through
    write_dataset/read_dataset (complex values exact)."""
    s = compute_spectra(make_response(stable=[1, 0, 1]))
    check_metadata(s)
    for name, var in list(s.data_vars.items()) + list(s.coords.items()):
        assert var.attrs["units"].strip() and var.attrs["long_name"].strip(), name
    path = write_dataset(s, tmp_path / "spectra.nc", stage="spectra", config_slice={"a": 1})
    back = read_dataset(path)
    np.testing.assert_array_equal(back["bearing_load"].values, s["bearing_load"].values)
    assert back["bearing_load"].attrs["units"] == "N or N*m"
    assert list(back["order_label"].values) == list(s["order_label"].values)


def test_unstable_speed_with_nan_response_is_flagged():
    """Reference: docs/conventions.md §4 — the response stage may leave NaN amplitudes and
    frequencies at an unstable speed; the spectra are still computed for the stable speeds
    (unchanged to 1e-15 against a run without that speed) and the unstable speed is NaN and
    flagged."""
    r = make_response(stable=[1, 0, 1])
    r["bearing_load"][1] = np.nan
    r["frequency"][1] = np.nan
    s = compute_spectra(r)
    ref = compute_spectra(r.isel(speed=[0, 2]))
    np.testing.assert_allclose(s["bearing_load"].values[[0, 2]], ref["bearing_load"].values,
                               rtol=1e-15)
    assert np.all(np.isnan(s["bearing_load_time"].values[1]))
    assert np.isnan(float(s["period"][1])) and int(s["period_is_exact"][1]) == 0
    assert s.attrs["unstable_speeds_rpm"] == "2000"


def test_stage_command_line(tmp_path):
    """Reference: compute_spectra called directly with the same options; the command line
    writes the same merged loads (exact, read back with the response file's lines) with the
    stage provenance and the slice options."""
    from pipeline.signal.spectra_file import read_spectra
    from pipeline.stages.spectra import main

    r = make_response()
    src = write_dataset(r, tmp_path / "resp.nc", stage="response", config_slice={})
    piece = '{"spectra": {"n_dominant": 2, "max_samples": 2048}}'
    assert main(["--input", str(src), "--slice", piece, "--output",
                 str(tmp_path / "s.nc")]) == 0
    assert "bearing_load" not in read_dataset(tmp_path / "s.nc")
    back = read_spectra(tmp_path / "s.nc", src)
    ref = compute_spectra(r, n_dominant=2, max_samples=2048)
    np.testing.assert_array_equal(back["bearing_load"].values, ref["bearing_load"].values)
    assert back.sizes["rank"] == 2 and back.attrs["stage"] == "spectra"


def test_histories_stored_only_at_the_listed_speeds_and_rebuilt_exactly(tmp_path):
    """Second method: time_history of a file that stores no history (synthesis of the
    stored lines over the stored window) equals the history compute_spectra stores with
    time_histories_rpm = 'all', bit for bit (the same computation); a listed speed stores
    only that speed; peak-to-peak values do not depend on the selection (exact)."""
    from pipeline.io import read_dataset, write_dataset
    from pipeline.signal.line_spectra import stored_spectra, time_history, with_derived

    r = make_response()
    full = compute_spectra(r)
    none = compute_spectra(r, time_histories_rpm=[])
    one = compute_spectra(r, time_histories_rpm=[2000.004])
    assert "cycle_fraction" not in none.dims and "bearing_load_time" not in none
    assert one["history_speed"].values.tolist() == [2000.0]
    assert np.array_equal(none["bearing_load_peak_to_peak"], full["bearing_load_peak_to_peak"])
    path = write_dataset(stored_spectra(none), tmp_path / "s.nc", stage="spectra",
                         config_slice={})
    back = with_derived(read_dataset(path))
    for i, speed in enumerate(full["speed"].values):
        t, hist = time_history(back, float(speed))
        assert np.array_equal(t, full["time"].values[i])
        assert np.array_equal(hist.transpose("bearing", "component", "cycle_fraction").values,
                              full["bearing_load_time"].values[i])
        _, mesh = time_history(back, float(speed), "mesh_force")
        assert np.array_equal(mesh.values, full["mesh_force_time"].values[i])


def test_file_leaves_out_what_the_lines_give_back(tmp_path):
    """Invariant: the spectra file holds no magnitude, phase or level (derived copies), and
    with_derived restores them equal to compute_spectra's (exact)."""
    from pipeline.io import read_dataset, write_dataset
    from pipeline.signal.line_spectra import derived_names, stored_spectra, with_derived

    s = compute_spectra(make_response(stable=[1, 0, 1]), time_histories_rpm=[])
    path = write_dataset(stored_spectra(s), tmp_path / "s.nc", stage="spectra", config_slice={})
    raw = read_dataset(path)
    assert derived_names(raw) == [] and len(derived_names(s)) == 8
    back = with_derived(raw)
    for name in derived_names(s):
        assert np.array_equal(back[name].values, s[name].values, equal_nan=True), name


def test_speed_selection():
    """Closed form: 'all', a list within 0.005 rpm (a 0.01 rpm label selects its speed),
    speeds of other blocks select nothing, any other string is refused."""
    from pipeline.signal.line_spectra import select_speeds

    sp = [5700.0, 2081.6326530612246, 6300.0]
    assert select_speeds(sp, "all").tolist() == [0, 1, 2]
    assert select_speeds(sp, [2081.63, 6300.0, 9000.0]).tolist() == [1, 2]
    assert select_speeds(sp, [2081.62]).tolist() == []
    assert select_speeds(sp, []).tolist() == []
    with pytest.raises(ValueError):
        select_speeds(sp, "some")


def test_file_leaves_the_lines_to_the_response_and_reads_back_bit_for_bit(tmp_path):
    """Invariant: the spectra file holds no complex variable (the merged lines are the
    response file's, summed by merged_line); read_spectra of it and its response file equals
    compute_spectra bit for bit (the same sums in the same order: coincident lattice lines,
    the real 0 Hz line, NaN at the unstable speed), every variable."""
    from pipeline.signal.spectra_file import LINES_ATTR, read_spectra, spectra_file

    r = read_dataset(write_dataset(make_response(stable=[1, 0, 1]), tmp_path / "r.nc",
                                   stage="response", config_slice={}))
    s = compute_spectra(r, time_histories_rpm=[])
    assert np.any(s["line_multiplicity"].values > 1)      # the merge is exercised
    stored = spectra_file(s, r)
    assert not any(np.iscomplexobj(v) for v in stored.data_vars.values())
    assert stored.attrs[LINES_ATTR].split() == ["bearing_load", "mesh_force",
                                                "dynamic_transmission_error"]
    np.testing.assert_array_equal(np.bincount(stored["merged_line"].values),
                                  s["line_multiplicity"].values)
    write_dataset(stored, tmp_path / "s.nc", stage="spectra", config_slice={})
    back = read_spectra(tmp_path / "s.nc", tmp_path / "r.nc")
    assert set(back.data_vars) == set(s.data_vars) | {"merged_line"}
    for name in s.data_vars:
        if s[name].dtype.kind in "fc":
            assert np.array_equal(back[name].values, s[name].values, equal_nan=True), name
        else:
            assert np.array_equal(back[name].values, s[name].values), name
    assert LINES_ATTR not in back.attrs


def test_lines_refused_from_a_response_of_other_speeds(tmp_path):
    """Negative control: the lines are rebuilt only from a response file of the same speeds
    (another block's file is refused, not silently merged)."""
    from pipeline.signal.spectra_file import spectra_file, with_lines

    stored = spectra_file(compute_spectra(make_response(), time_histories_rpm=[]),
                          make_response())
    with pytest.raises(ValueError, match="other speeds"):
        with_lines(stored, make_response(speeds=(1000.0, 2000.0, 3500.0)))
