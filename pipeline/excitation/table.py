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

In angle, each level is interpolated periodically (``excitation.interpolation``):

- ``linear`` (default): piecewise linear between the table angles. A **jump** (a tooth pair
  entering or leaving contact in a potential-energy stiffness model) is written as two rows
  at the same angle, the value before the jump first; a closing row at the period end
  whose value differs from the first row's is the value just before a jump at the period
  start. Linear interpolation never overshoots: since the STE of every level is piecewise
  linear on the union of the table angles, STE growing with torque at those angles (checked,
  both sides of every jump) means it grows everywhere, and with PCHIP (monotone) between
  levels the stiffness of eq. 5 is positive at every angle. Its cost on a smooth table is the
  O(h²) interpolation error: the line of order n of a smooth STE sampled at N angles per
  mesh period is attenuated by about (π n / N)² / 3 (0.6 % for n = 1, N = 24).
- ``spline``: a periodic cubic spline, O(h⁴) accurate on a smooth table with few angles, but it
  rings next to a jump (overshoot of about 10 % of the jump, decaying by 2 − √3 per table
  step), which invents stiffness peaks and can make the stiffness negative between table
  angles; tables with jumps (repeated angles) are refused with it.

:func:`breakpoints` gives the angles where the interpolant may kink or jump, so that
:func:`pipeline.fourier.piecewise_lines` integrates it exactly segment by segment.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline, PchipInterpolator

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
    interpolation: str = "linear"


def table_span(pinion_teeth: int, angle_span: str) -> float:
    """Angle period [rad] of a table: 2π/z₁ (``mesh_period``) or 2π (``revolution``)."""
    if angle_span == "mesh_period":
        return 2.0 * np.pi / pinion_teeth
    if angle_span == "revolution":
        return 2.0 * np.pi
    raise TableError(f"angle_span must be 'mesh_period' or 'revolution', got {angle_span!r}")


def read_ste_table(path: str | Path, pinion_teeth: int, angle_span: str = "mesh_period",
                   interpolation: str = "linear"):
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
        Missing file or columns, non-numbers or NaN, fewer than two torque levels, torque
        levels out of order, angles not increasing, gaps or an incomplete period, STE not
        increasing with torque, a jump (repeated angle) with ``spline``.
    """
    if interpolation not in INTERPOLATIONS:
        raise TableError(f"excitation.interpolation must be one of {list(INTERPOLATIONS)}, got "
                         f"{interpolation!r}")
    path = Path(path)
    if not path.is_file():
        raise TableError(f"no such file: {path}")
    span = table_span(pinion_teeth, angle_span)
    rows = _read_rows(path)
    torque_col = rows[:, 0]
    if np.any(np.diff(torque_col) < 0):
        bad = int(np.argmax(np.diff(torque_col) < 0)) + 1
        raise TableError(
            f"torque_Nm is not monotonic: data row {bad + 1} ({torque_col[bad]:g} N·m) comes "
            f"after {torque_col[bad - 1]:g} N·m (group rows by increasing torque level)"
        )
    levels, starts = np.unique(torque_col, return_index=True)
    if levels.size < 2:
        raise TableError(f"needs at least two torque levels for the stiffness (eq. 5), found "
                         f"{levels.size}")
    if levels[0] <= 0:
        raise TableError(f"torque levels must be positive, found {levels[0]:g} N·m")
    bounds = list(starts) + [len(rows)]
    angles, stes, closing = [], [], []
    for i, level in enumerate(levels):
        block = rows[bounds[i]:bounds[i + 1]]
        theta = np.radians(block[:, 1])
        theta, ste, last = _check_level(theta, block[:, 2], span, level, interpolation)
        angles.append(theta)
        stes.append(ste)
        closing.append(last)
    table = SteTable(torques=levels, angles=tuple(angles), ste=tuple(stes), span=span,
                     closing=tuple(closing), interpolation=interpolation)
    _check_monotonic_in_torque(table)
    return table


def _read_rows(path: Path) -> np.ndarray:
    with open(path, encoding="utf-8", newline="") as handle:
        lines = [line for line in handle if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise TableError("the file holds no header and no data")
    reader = csv.reader(lines)
    header = [h.strip() for h in next(reader)]
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise TableError(f"missing column(s) {missing}; the header must name {list(COLUMNS)}")
    index = [header.index(c) for c in COLUMNS]
    data = []
    for number, row in enumerate(reader, start=1):
        try:
            values = [float(row[j]) for j in index]
        except (ValueError, IndexError) as exc:
            raise TableError(f"data row {number}: cannot read three numbers from {row}") from exc
        if not all(np.isfinite(values)):
            raise TableError(f"data row {number}: NaN or infinite value in {row}")
        data.append(values)
    if not data:
        raise TableError("the file has a header but no data rows")
    return np.asarray(data)


def _check_level(theta, ste, span, level, interpolation="linear"):
    """Checked angles, STE and the value just before the period end of one level."""
    steps = np.diff(theta)
    if np.any(steps < 0):
        raise TableError(f"torque level {level:g} N·m: pinion angles must increase")
    repeated = steps == 0
    if np.any(repeated) and interpolation != "linear":
        where = np.degrees(theta[1:][repeated][0])
        raise TableError(f"torque level {level:g} N·m: repeated angle {where:.6g} deg (a jump) "
                         f"needs excitation.interpolation: linear (a spline rings at a jump)")
    if np.any(repeated[1:] & repeated[:-1]):
        where = np.degrees(theta[2:][repeated[1:] & repeated[:-1]][0])
        raise TableError(f"torque level {level:g} N·m: angle {where:.6g} deg appears more than "
                         f"twice (a jump is two rows: the value before, then after)")
    if theta[0] < -1e-9 or theta[-1] > span * (1 + 1e-9):
        raise TableError(f"torque level {level:g} N·m: angles must lie in [0, "
                         f"{np.degrees(span):.6g}] deg")
    last = float(ste[0])
    if theta.size >= 2 and abs(theta[-1] - (theta[0] + span)) < 1e-9 * span:
        # the closing point of the period: the value just before the period end
        last = float(ste[-1]) if interpolation == "linear" else last
        theta, ste = theta[:-1], ste[:-1]
    if np.unique(theta).size < 4:
        raise TableError(f"torque level {level:g} N·m: needs at least 4 angles per period")
    steps = np.diff(np.concatenate([theta, [theta[0] + span]]))
    typical = np.median(steps[steps > 0])
    if steps.max() > 1.5 * typical:
        where = int(np.argmax(steps))
        raise TableError(
            f"torque level {level:g} N·m: gap of {np.degrees(steps[where]):.4g} deg after "
            f"{np.degrees(theta[where]):.6g} deg (typical step {np.degrees(typical):.4g} deg); "
            f"the angles must cover the whole period of {np.degrees(span):.6g} deg"
        )
    return theta, ste, last


def _periodic_spline(theta, ste, span):
    x = np.concatenate([theta, [theta[0] + span]])
    y = np.concatenate([ste, [ste[0]]])
    return CubicSpline(x, y, bc_type="periodic")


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


def _level_at(table: SteTable, i: int, angles, side="right") -> np.ndarray:
    theta0 = table.angles[i][0]
    reduced = theta0 + np.mod(np.asarray(angles, dtype=float) - theta0, table.span)
    if table.interpolation == "spline":
        return _periodic_spline(table.angles[i], table.ste[i], table.span)(reduced)
    closing = table.closing[i] if table.closing else table.ste[i][0]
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
    return PchipInterpolator(table.torques, per_level, axis=0)(np.clip(torques, low, high))
