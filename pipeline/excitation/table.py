"""STE tables of external tooth-contact codes: reading, checking and interpolation.

Format (CSV, UTF-8; lines starting with ``#`` are comments; one header line):

=================  =====  ==============================================================
column             unit   meaning
=================  =====  ==============================================================
torque_Nm          N·m    torque on the **driving** gear of the pair (the pinion)
pinion_angle_deg   deg    pinion angle, from 0 over one mesh period (360°/z₁) or one
                          pinion revolution (``angle_span: revolution``), end excluded
ste_m              m      loaded STE along the line of action (eq. 2) or at rm (eq. 3)
=================  =====  ==============================================================

Rows are grouped by torque level, levels in increasing order, each with increasing angles;
at least two torque levels are needed for the stiffness of eq. 5. STE must grow with torque
at every angle (a positive stiffness). Between torque levels the STE is interpolated with a
monotone piecewise-cubic Hermite interpolant (PCHIP; linear for two levels, exact for an STE
linear in torque). There is no extrapolation.

In angle, each level is interpolated periodically (``excitation.interpolation``). A **jump**
(a tooth pair entering or leaving contact in a potential-energy stiffness model) is written
as two rows at the same angle, the value before the jump first; a closing row at the period
end whose value differs from the first row's is the value just before a jump at the period
start. Both interpolants hold such jumps exactly:

- ``spline`` (default): a periodic cubic spline, or with jumps a not-a-knot cubic spline on
  each arc between them. O(h⁴): on a smooth table of 24 angles per mesh period, lines 1–4 of
  the stiffness within 0.003–0.2 % (``benchmarks/bench_table_lines.py``). Next to a step
  between two rows (a jump the table does not mark) it rings: overshoot of the stiffness
  curve by 4–9 % of the step, decaying by 2 − √3 per row, which the stored k(θ) and its
  peak-to-peak value show; the lines are not hurt by it (within 0.03 % of the linear
  interpolant's on lines 1–4 of a 1,000-row table, and closer to the continuous stiffness at
  40–300 rows). The torque check below is made at the rows and midway between them.
- ``linear``: piecewise linear. It never overshoots: the STE of every level is piecewise
  linear on the union of the table angles, so STE growing with torque at those angles
  (checked, both sides of every jump) means it grows everywhere, and with PCHIP (monotone)
  between levels the stiffness of eq. 5 is positive at every angle. Its cost is the O(h²)
  interpolation error: line n of a smooth STE sampled at N angles per mesh period is
  attenuated by about (π n / N)² / 3 (lines 1–4 off by 0.6–9 % at N = 24, 0.2–2 % at 48).

Both cubic interpolants (the splines in angle, PCHIP in torque) are
:mod:`pipeline.excitation.cubic`'s: SciPy's algorithms in NumPy, so that the ``ste`` stage,
which imports this module for every mesh, does not import ``scipy.interpolate``.

:func:`breakpoints` gives the angles where the interpolant may kink or jump, so that
:func:`pipeline.signal.fourier.piecewise_lines` integrates it exactly segment by segment.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipeline.excitation.cubic import cubic_spline, pchip

COLUMNS = ("torque_Nm", "pinion_angle_deg", "ste_m")
INTERPOLATIONS = ("linear", "spline")


class TableError(ValueError):
    """An STE table that cannot be used (the message says which row or level, and why)."""


@dataclass(frozen=True)
class SteTable:
    """A checked STE table.

    Attributes
    ----------
    torques : array (n_T,), N·m
        Driver torque levels, increasing.
    angles : tuple of arrays, rad
        Pinion angles of each level, increasing, within [0, span).
    ste : tuple of arrays, m
        STE at each level and angle.
    span : float, rad
        Angle period covered by the table (one mesh period or one revolution).
    closing : tuple of float, m
        STE of each level just before the period end θ₀ + span (the first row's value, or a
        closing row's: a jump at the period start).
    interpolation : {"linear", "spline"}
        Interpolant in angle (module docstring).

    Repeated angles (jumps, ``linear`` only) hold the value before the jump first.
    """

    torques: np.ndarray
    angles: tuple
    ste: tuple
    span: float
    closing: tuple = ()
    interpolation: str = "spline"


def table_span(pinion_teeth: int, angle_span: str) -> float:
    """Angle period [rad] of a table: 2π/z₁ (``mesh_period``) or 2π (``revolution``)."""
    if angle_span == "mesh_period":
        return 2.0 * np.pi / pinion_teeth
    if angle_span == "revolution":
        return 2.0 * np.pi
    raise TableError(f"angle_span must be 'mesh_period' or 'revolution', got {angle_span!r}")


def read_ste_table(path: str | Path, pinion_teeth: int, angle_span: str = "mesh_period",
                   interpolation: str = "spline"):
    """Read and check an STE table (format in the module docstring).

    Parameters
    ----------
    path : path of the CSV file
    pinion_teeth : int
        z₁ of the driving gear (sets the mesh period).
    angle_span : {"mesh_period", "revolution"}
    interpolation : {"linear", "spline"}
        Interpolant in angle (module docstring).

    Raises
    ------
    TableError
        Missing or empty file, missing columns, non-numbers or NaN, fewer than two torque
        levels, a torque level ≤ 0, torque levels out of order, angles not increasing, a row
        repeated (same torque, angle and STE), gaps or an incomplete period, STE not
        increasing with torque. The message names the file line (1-based, comments and
        blank lines counted) and the fix.
    """
    if interpolation not in INTERPOLATIONS:
        raise TableError(f"excitation.interpolation must be one of {list(INTERPOLATIONS)}, got "
                         f"{interpolation!r}")
    path = Path(path)
    if not path.is_file():
        raise TableError(f"no such file: {path} (give the CSV's path relative to the study "
                         f"folder, columns {', '.join(COLUMNS)})")
    span = table_span(pinion_teeth, angle_span)
    rows, line_of = _read_rows(path)
    torque_col = rows[:, 0]
    if np.any(np.diff(torque_col) < 0):
        bad = int(np.argmax(np.diff(torque_col) < 0)) + 1
        raise TableError(
            f"line {line_of[bad]}: torque_Nm is not monotonic: data row {bad + 1} "
            f"({torque_col[bad]:g} N·m) comes after {torque_col[bad - 1]:g} N·m on line "
            f"{line_of[bad - 1]} (group rows by increasing torque level)"
        )
    levels, starts = np.unique(torque_col, return_index=True)
    if levels.size < 2:
        raise TableError(f"needs at least two torque levels for the stiffness (eq. 5), found "
                         f"{levels.size} ({', '.join(f'{t:g}' for t in levels)} N·m): add the "
                         "rows of a second torque_Nm level (N·m on the driving gear) around "
                         "the operating torques")
    if levels[0] <= 0:
        raise TableError(f"line {line_of[starts[0]]}: torque levels must be positive, found "
                         f"{levels[0]:g} N·m (torque_Nm is the magnitude of the driver torque, "
                         "N·m > 0; give drive and coast as meshes.<m>.flank)")
    bounds = list(starts) + [len(rows)]
    angles, stes, closing = [], [], []
    for i, level in enumerate(levels):
        block = rows[bounds[i]:bounds[i + 1]]
        theta = np.radians(block[:, 1])
        theta, ste, last = _check_level(theta, block[:, 2], span, level,
                                        line_of[bounds[i]:bounds[i + 1]])
        angles.append(theta)
        stes.append(ste)
        closing.append(last)
    table = SteTable(torques=levels, angles=tuple(angles), ste=tuple(stes), span=span,
                     closing=tuple(closing), interpolation=interpolation)
    _check_monotonic_in_torque(table)
    return table


def _read_rows(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """The data rows (n, 3: torque, angle, STE) and the file line number (1-based) of each."""
    with open(path, encoding="utf-8", newline="") as handle:
        numbered = [(number, line) for number, line in enumerate(handle, start=1)
                    if line.strip() and not line.lstrip().startswith("#")]
    if not numbered:
        raise TableError("the file holds no header and no data (an empty file): write the "
                         f"header {','.join(COLUMNS)} and one row per torque level and angle")
    header_line, header_text = numbered[0]
    header = [h.strip() for h in next(csv.reader([header_text]))]
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise TableError(f"line {header_line}: missing column(s) {missing} in the header "
                         f"{header}; the header must name {list(COLUMNS)} (units in the names: "
                         "N·m, deg, m)")
    index = [header.index(c) for c in COLUMNS]
    data, line_of = [], []
    for (number, _), row in zip(numbered[1:], csv.reader(t for _, t in numbered[1:]),
                                strict=True):
        try:
            values = [float(row[j]) for j in index]
        except (ValueError, IndexError) as exc:
            raise TableError(f"line {number}: cannot read three numbers ({', '.join(COLUMNS)}) "
                             f"from {row}: every cell must be a plain number (SI: N·m, deg, "
                             "m; '.' as decimal point)") from exc
        if not all(np.isfinite(values)):
            raise TableError(f"line {number}: NaN or infinite value in {row}: give every "
                             "torque, angle and STE as a finite number (drop rows without a "
                             "computed STE, then the angle grid must still be complete)")
        data.append(values)
        line_of.append(number)
    if not data:
        raise TableError("the file has a header but no data rows: add one row per torque "
                         f"level and angle ({', '.join(COLUMNS)})")
    return np.asarray(data), np.asarray(line_of)


def _check_level(theta, ste, span, level, lines):
    """Checked angles, STE and the value just before the period end of one level (``lines``:
    the file line of each row, for the messages)."""
    steps = np.diff(theta)
    if np.any(steps < 0):
        bad = int(np.argmax(steps < 0)) + 1
        raise TableError(f"line {lines[bad]}: torque level {level:g} N·m: pinion angles must "
                         f"increase, {np.degrees(theta[bad]):.6g} deg comes after "
                         f"{np.degrees(theta[bad - 1]):.6g} deg on line {lines[bad - 1]} (sort "
                         "the rows of each level by pinion_angle_deg)")
    repeated = steps == 0
    if np.any(repeated[1:] & repeated[:-1]):
        bad = int(np.argmax(repeated[1:] & repeated[:-1])) + 2
        raise TableError(f"line {lines[bad]}: torque level {level:g} N·m: angle "
                         f"{np.degrees(theta[bad]):.6g} deg appears more than twice (a jump is "
                         "two rows: the value before, then after)")
    same = repeated & (np.diff(ste) == 0)
    if np.any(same):
        bad = int(np.argmax(same)) + 1
        raise TableError(f"line {lines[bad]} repeats line {lines[bad - 1]} (torque {level:g} "
                         f"N·m, angle {np.degrees(theta[bad]):.6g} deg, same STE): delete one "
                         "of them (two rows at one angle are a jump: the value before, then "
                         "after)")
    if theta[0] < -1e-9 or theta[-1] > span * (1 + 1e-9):
        bad = 0 if theta[0] < -1e-9 else theta.size - 1
        raise TableError(f"line {lines[bad]}: torque level {level:g} N·m: angles must lie in "
                         f"[0, {np.degrees(span):.6g}] deg (one period, "
                         "excitation.angle_span), found "
                         f"{np.degrees(theta[bad]):.6g} deg")
    last = float(ste[0])
    if theta.size >= 2 and abs(theta[-1] - (theta[0] + span)) < 1e-9 * span:
        # the closing point of the period: the value just before the period end
        last = float(ste[-1])
        theta, ste, lines = theta[:-1], ste[:-1], lines[:-1]
    if np.unique(theta).size < 4:
        raise TableError(f"line {lines[0]}: torque level {level:g} N·m: needs at least 4 "
                         f"angles per period, found {np.unique(theta).size}")
    steps = np.diff(np.concatenate([theta, [theta[0] + span]]))
    typical = np.median(steps[steps > 0])
    if steps.max() > 1.5 * typical:
        where = int(np.argmax(steps))
        raise TableError(
            f"line {lines[where]}: torque level {level:g} N·m: gap of "
            f"{np.degrees(steps[where]):.4g} deg after {np.degrees(theta[where]):.6g} deg "
            f"(typical step {np.degrees(typical):.4g} deg); the angles must cover the whole "
            f"period of {np.degrees(span):.6g} deg: add the missing rows"
        )
    return theta, ste, last


def _periodic_linear(theta, ste, closing, span, angles, side="right"):
    """Piecewise-linear periodic interpolant at ``angles`` already reduced to
    [θ₀, θ₀ + span); at a jump the value after it (``side="right"``) or before it."""
    x = np.concatenate([theta, [theta[0] + span]])
    y = np.concatenate([ste, [closing]])
    # "right": the last node at or before the angle (the second row of a jump);
    # "left": the last node strictly before it (the segment ending on the jump's first row)
    index = np.clip(np.searchsorted(x, angles, side=side) - 1, 0, x.size - 2)
    width = x[index + 1] - x[index]
    with np.errstate(invalid="ignore", divide="ignore"):
        weight = np.where(width > 0, (angles - x[index]) / width, 1.0)
    return y[index] + weight * (y[index + 1] - y[index])


def _spline_arcs(theta, ste, closing, span):
    """Cubic splines between the jumps of one level: (start angle of the period seen from the
    first jump, start angles of the arcs, their not-a-knot splines); a single periodic
    spline when the level has no jump."""
    x = np.concatenate([theta, [theta[0] + span]])
    y = np.concatenate([ste, [closing]])
    jump = np.flatnonzero((np.diff(x) == 0) & (np.diff(y) != 0))
    if jump.size == 0 and closing == ste[0]:
        keep = np.append(np.diff(x) > 0, True)  # a repeated row of one value is no jump
        return x[0], np.array([x[0]]), [cubic_spline(x[keep], y[keep], periodic=True)]
    # two periods unrolled, the closing value at θ₀ + S as the left limit of the second
    length = x.size
    x2 = np.concatenate([x, x[:-1] + span, [x[0] + 2 * span]])
    y2 = np.concatenate([y, y[:-1], [closing]])
    first = int(jump[0]) if jump.size else length - 1  # a jump at the period start
    x_r, y_r = x2[first + 1:first + length + 1], y2[first + 1:first + length + 1]
    cuts = np.flatnonzero(np.diff(x_r) == 0) + 1
    starts, splines = [], []
    for xs, ys in zip(np.split(x_r, cuts), np.split(y_r, cuts), strict=True):
        keep = np.append(np.diff(xs) > 0, True)
        if keep.sum() < 2:
            continue
        starts.append(xs[0])
        splines.append(cubic_spline(xs[keep], ys[keep]))  # not-a-knot; 2 or 3 rows: line, parabola
    return x_r[0], np.array(starts), splines


def _spline_at(theta, ste, closing, span, angles, side="right"):
    """The spline interpolant of one level (cut at its jumps) at ``angles`` [rad]."""
    origin, starts, splines = _spline_arcs(theta, ste, closing, span)
    reduced = origin + np.mod(np.asarray(angles, dtype=float) - origin, span)
    if side == "left":  # the period start seen from the left is the period end
        reduced = np.where(reduced == origin, origin + span, reduced)
    arc = np.clip(np.searchsorted(starts, reduced, side=side) - 1, 0, len(splines) - 1)
    out = np.empty(reduced.shape)
    for j, spline in enumerate(splines):
        out[arc == j] = spline(reduced[arc == j])
    return out


def _level_at(table: SteTable, i: int, angles, side="right") -> np.ndarray:
    theta0 = table.angles[i][0]
    closing = table.closing[i] if table.closing else table.ste[i][0]
    if table.interpolation == "spline":
        return _spline_at(table.angles[i], table.ste[i], closing, table.span, angles, side)
    reduced = theta0 + np.mod(np.asarray(angles, dtype=float) - theta0, table.span)
    if side == "left":  # the period start seen from the left is the period end
        reduced = np.where(reduced == theta0, theta0 + table.span, reduced)
    return _periodic_linear(table.angles[i], table.ste[i], closing, table.span, reduced, side)


def _at_angles(table: SteTable, angles, side="right") -> np.ndarray:
    """STE of every torque level at the given angles (n_T, n_angles); at a jump, the value
    after it (``side="right"``) or before it (``"left"``)."""
    out = np.empty((table.torques.size, np.size(angles)))
    for i in range(table.torques.size):
        out[i] = _level_at(table, i, angles, side)
    return out


def breakpoints(table: SteTable) -> np.ndarray:
    """Angles [rad] in [0, span) where the angle interpolant of some level may kink or jump:
    the union of the table angles (the interpolant is smooth between them)."""
    return np.unique(np.mod(np.concatenate(table.angles), table.span))


def _check_monotonic_in_torque(table: SteTable) -> None:
    grid = np.unique(np.concatenate(table.angles))
    if table.interpolation == "spline":  # a spline may ring between the rows: midpoints too
        ends = np.append(grid[1:], grid[0] + table.span)
        grid = np.unique(np.concatenate([grid, 0.5 * (grid + ends)]))
    # both sides of every table angle: on a linear interpolant that proves it everywhere
    values = np.concatenate([_at_angles(table, grid, "right"), _at_angles(table, grid, "left")],
                            axis=1)
    grid = np.concatenate([grid, grid])
    rising = np.diff(values, axis=0)
    if np.any(rising <= 0):
        i, j = np.unravel_index(int(np.argmin(rising)), rising.shape)
        raise TableError(
            f"STE does not increase with torque between {table.torques[i]:g} and "
            f"{table.torques[i + 1]:g} N·m at {np.degrees(grid[j]):.6g} deg: the mesh stiffness "
            f"there would not be positive"
        )


def interpolate_ste(table: SteTable, torques, angles) -> np.ndarray:
    """STE [m] at driver torques [N·m] and pinion angles [rad] (n_torques, n_angles).

    Raises
    ------
    TableError
        A torque outside the table's range (no extrapolation).
    """
    torques = np.atleast_1d(np.asarray(torques, dtype=float))
    low, high = table.torques[0], table.torques[-1]
    outside = (torques < low * (1 - 1e-12)) | (torques > high * (1 + 1e-12))
    if np.any(outside):
        raise TableError(f"torque {torques[outside][0]:g} N·m is outside the table range "
                         f"{low:g}–{high:g} N·m (no extrapolation)")
    per_level = _at_angles(table, angles)
    return pchip(table.torques, per_level)(np.clip(torques, low, high))
