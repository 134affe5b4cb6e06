"""STE tables of external tooth-contact codes: reading, checks, interpolation."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.excitation.table import TableError, interpolate_ste, read_ste_table
from pipeline.stages.stiffness import central_difference_stiffness

from support import linear_table

TEETH = 23


def test_linear_table_recovers_its_slope(tmp_path):
    """Closed form: STE = e(θ) + T c(θ) gives k = 1/(r c(θ)) by eq. 5 (1e-9 rel.)."""
    angles, slope = linear_table(tmp_path / "t.csv", TEETH, [500.0, 1000.0, 1500.0, 2500.0])
    table = read_ste_table(tmp_path / "t.csv", TEETH)
    radius = 0.05
    for torque in (600.0, 1000.0, 2000.0):
        levels = torque * np.array([0.98, 1.0, 1.02])
        ste = interpolate_ste(table, levels, angles)
        k = central_difference_stiffness(levels, ste, radius)
        np.testing.assert_allclose(k, 1.0 / (radius * slope), rtol=1e-9)


def test_two_level_table_interpolates_linearly(tmp_path):
    """Closed form: with two levels the torque interpolation is linear (exact for linear STE)."""
    angles, slope = linear_table(tmp_path / "t.csv", TEETH, [500.0, 1500.0])
    table = read_ste_table(tmp_path / "t.csv", TEETH)
    ste = interpolate_ste(table, [1000.0], angles)[0]
    expected = interpolate_ste(table, [500.0], angles)[0] + 500.0 * slope
    np.testing.assert_allclose(ste, expected, rtol=1e-12)


def test_angle_interpolation_is_periodic(tmp_path):
    """The periodic spline returns the table values at the table angles and wraps at the span."""
    angles, _ = linear_table(tmp_path / "t.csv", TEETH, [500.0, 1500.0], points=40)
    table = read_ste_table(tmp_path / "t.csv", TEETH)
    span = 2 * np.pi / TEETH
    at_nodes = interpolate_ste(table, [500.0], angles)[0]
    np.testing.assert_allclose(at_nodes, table.ste[0], rtol=1e-12)
    shifted = interpolate_ste(table, [500.0], angles + span)[0]
    np.testing.assert_allclose(shifted, at_nodes, rtol=1e-12)


def test_closing_point_of_period_is_accepted(tmp_path):
    """A table that repeats the first angle at the end of the period is read as periodic."""
    angles, _ = linear_table(tmp_path / "t.csv", TEETH, [500.0, 1500.0], points=24)
    text = (tmp_path / "t.csv").read_text().splitlines()
    span = 360.0 / TEETH
    rows = [text[0], text[1]]
    for level in (500.0, 1500.0):
        block = [r for r in text[2:] if float(r.split(",")[0]) == level]
        rows += block + [f"{level!r},{span!r},{block[0].split(',')[2]}"]
    (tmp_path / "c.csv").write_text("\n".join(rows) + "\n")
    table = read_ste_table(tmp_path / "c.csv", TEETH)
    assert table.angles[0].size == 24


def _write(tmp_path, body: str):
    path = tmp_path / "bad.csv"
    path.write_text(body)
    return path


def _good_rows(levels=(500.0, 1500.0), points=12, skip=None, nan_at=None):
    span = 360.0 / TEETH
    lines = ["torque_Nm,pinion_angle_deg,ste_m"]
    for level in levels:
        for i in range(points):
            if skip is not None and i in skip:
                continue
            value = "nan" if nan_at == (level, i) else f"{1e-8 * level + 1e-7 * np.sin(i):.17g}"
            lines.append(f"{level},{i * span / points},{value}")
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (_good_rows(levels=(500.0,)), "at least two torque levels"),
        (_good_rows(levels=(1500.0, 500.0)), "not monotonic"),
        (_good_rows(skip={4, 5, 6}), "gap"),
        (_good_rows(nan_at=(1500.0, 3)), "NaN"),
        ("torque_Nm,angle,ste_m\n1,2,3\n", "missing column"),
        ("torque_Nm,pinion_angle_deg,ste_m\n", "no data rows"),
        ("torque_Nm,pinion_angle_deg,ste_m\n500,0,abc\n", "cannot read"),
        (_good_rows(levels=(-500.0, 500.0)), "positive"),
    ],
    ids=["one-level", "torque-order", "gap", "nan", "columns", "empty", "text", "negative"],
)
def test_bad_tables_are_refused(tmp_path, body, message):
    """Every malformed table gives a TableError saying what is wrong."""
    with pytest.raises(TableError, match=message):
        read_ste_table(_write(tmp_path, body), TEETH)


def test_ste_decreasing_with_torque_is_refused(tmp_path):
    body = _good_rows().replace("torque_Nm", "torque_Nm")
    lines = body.splitlines()
    # make the higher level's STE smaller than the lower level's at every angle
    flipped = [lines[0]] + lines[1:13] + [
        ",".join(r.split(",")[:2] + [repr(-1.0)]) for r in lines[13:]
    ]
    with pytest.raises(TableError, match="does not increase with torque"):
        read_ste_table(_write(tmp_path, "\n".join(flipped) + "\n"), TEETH)


def test_out_of_range_torque_is_refused(tmp_path):
    linear_table(tmp_path / "t.csv", TEETH, [500.0, 1500.0])
    table = read_ste_table(tmp_path / "t.csv", TEETH)
    with pytest.raises(TableError, match="outside the table range"):
        interpolate_ste(table, [1600.0], np.array([0.0]))


def test_missing_file_is_refused(tmp_path):
    with pytest.raises(TableError, match="no such file"):
        read_ste_table(tmp_path / "none.csv", TEETH)


def _jump_rows(levels=(500.0, 1500.0), points=12, jump_at=5, closing=None, repeat=True):
    """Rows of a table with a jump at angle index ``jump_at`` (value before, then after):
    STE = 1e-8 T (1 + 0.5 [angle index ≥ jump_at]), optionally a closing row at the period
    end whose value is ``closing`` × the first row's; ``repeat=False``: no "before" row (a
    step between adjacent angles)."""
    span = 360.0 / TEETH
    lines = ["torque_Nm,pinion_angle_deg,ste_m"]
    for level in levels:
        for i in range(points):
            value = 1e-8 * level * (1.5 if i >= jump_at else 1.0)
            if i == jump_at and repeat:
                lines.append(f"{level},{i * span / points},{1e-8 * level}")
            lines.append(f"{level},{i * span / points},{value}")
        if closing is not None:
            lines.append(f"{level},{span},{closing * 1e-8 * level}")
    return "\n".join(lines) + "\n"


def test_jump_is_two_rows_at_one_angle(tmp_path):
    """Closed form: a repeated angle is a jump of the linear interpolant, the first row the
    value before it (left limit), the second after it; midway between rows the value is the
    mean of the neighbours (exact for a piecewise-linear function)."""
    table = read_ste_table(_write(tmp_path, _jump_rows()), TEETH, interpolation="linear")
    step = 2 * np.pi / TEETH / 12
    at = np.array([5 * step - 1e-9, 5 * step, 5 * step + 1e-9, 4.5 * step, 5.5 * step])
    ste = interpolate_ste(table, [500.0], at)[0]
    np.testing.assert_allclose(ste, 5e-6 * np.array([1.0, 1.5, 1.5, 1.0, 1.5]), rtol=1e-6)
    assert table.angles[0].size == 13


def test_closing_row_with_another_value_is_a_jump_at_the_period_start(tmp_path):
    """A closing row whose value differs from the first row's gives the value just before the
    period end: the interpolant ramps to it over the last step (linear, closed form)."""
    table = read_ste_table(_write(tmp_path, _jump_rows(jump_at=20, closing=2.0)), TEETH,
                           interpolation="linear")
    span = 2 * np.pi / TEETH
    ste = interpolate_ste(table, [500.0], [span * (1 - 0.5 / 12), 0.0])[0]
    np.testing.assert_allclose(ste, 5e-6 * np.array([1.5, 1.0]), rtol=1e-12)


def test_spline_interpolation_holds_jumps_exactly(tmp_path):
    """Closed form: with jumps the spline is cut there, so a level that is constant between
    its jumps (a square wave: a jump at the fifth row and, by the closing row, one at the
    period start) is reproduced exactly on both sides, without ringing."""
    table = read_ste_table(_write(tmp_path, _jump_rows(closing=1.5)), TEETH,
                           interpolation="spline")
    fine = np.linspace(0.0, 2 * np.pi / TEETH, 1201)[:-1]
    ste = interpolate_ste(table, [500.0], fine)[0]
    step = 2 * np.pi / TEETH / 12
    expected = 5e-6 * np.where(fine >= 5 * step * (1 - 1e-12), 1.5, 1.0)
    np.testing.assert_allclose(ste, expected, rtol=1e-9)
    with pytest.raises(TableError, match="interpolation must be one of"):
        read_ste_table(_write(tmp_path, _jump_rows()), TEETH, interpolation="cubic")


def test_angle_repeated_three_times_is_refused(tmp_path):
    body = _jump_rows().splitlines()
    body.insert(7, body[6])
    with pytest.raises(TableError, match="more than twice"):
        read_ste_table(_write(tmp_path, "\n".join(body) + "\n"), TEETH)


def test_torque_check_covers_both_sides_of_a_jump(tmp_path):
    """The value before a jump is checked too: there the higher level's STE is below the
    lower level's (only the left limit is wrong, the right limits rise)."""
    lines = _jump_rows().splitlines()
    high = [i for i, r in enumerate(lines) if r.startswith("1500.0,")]
    before = high[5]  # the higher level's row before the jump
    fields = lines[before].split(",")
    lines[before] = ",".join(fields[:2] + ["1e-9"])
    with pytest.raises(TableError, match="does not increase with torque"):
        read_ste_table(_write(tmp_path, "\n".join(lines) + "\n"), TEETH)


def test_linear_interpolation_never_overshoots_where_the_spline_rings(tmp_path):
    """A steep step between two adjacent rows (no repeated angle): the linear interpolant
    stays within the table's range, the periodic cubic spline overshoots it (Gibbs-like
    ringing, which the stored stiffness curve shows)."""
    path = _write(tmp_path, _jump_rows(repeat=False))
    fine = np.linspace(0.0, 2 * np.pi / TEETH, 2001)[:-1]
    linear = interpolate_ste(read_ste_table(path, TEETH, interpolation="linear"), [500.0],
                             fine)[0]
    spline = interpolate_ste(read_ste_table(path, TEETH, interpolation="spline"), [500.0],
                             fine)[0]
    low, high = 5e-6, 7.5e-6
    assert linear.min() >= low * (1 - 1e-12) and linear.max() <= high * (1 + 1e-12)
    assert spline.max() > high * 1.02 or spline.min() < low * 0.98
