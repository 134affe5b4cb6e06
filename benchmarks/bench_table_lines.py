"""Benchmark: stiffness lines of a tabulated STE with jumps, old resampling against the lines
of the interpolant.

Run: ``python benchmarks/bench_table_lines.py``. A potential-energy-like mesh stiffness
(single and double tooth contact, contact ratio 1.6, parabolic variation within each zone,
jumps where a pair enters or leaves) is tabulated at 1,000 angles per mesh period as a
linear-mesh STE table (STE = T/(r k), three torque levels, no repeated angles: each jump
falls between two rows). Prints, for mesh orders 1–4, the error of the stiffness lines:

- ``spline/DFT N``: the former way, the periodic spline sampled at N points per period and
  its DFT (N = ``ste.points_per_period``), against the spline's exact lines;
- ``linear/exact`` and ``spline/exact``: the lines of each interpolant by
  :func:`pipeline.signal.fourier.piecewise_lines` (what the ste stage stores, for any N), against
  the exact lines of the continuous stiffness (quadrature with the true jump angles as
  breakpoints): the table's own resolution limit, with the convergence figure, the nodes
  per period and the seconds.

Then the price of each interpolant on a smooth table with few angles (k = k̄(1 + 0.1 sin φ +
0.05 sin 2φ + 0.03 sin 3φ + 0.02 sin 4φ), 24 and 48 angles per period): the error of the
interpolant's lines 1–4 against the exact ones.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from pipeline.excitation.lines import central_difference_stiffness
from pipeline.excitation.table import breakpoints, interpolate_ste, read_ste_table
from pipeline.signal.fourier import line_amplitudes, piecewise_lines

TEETH, RADIUS, POINTS = 23, 0.05, 1000
SPAN = 2 * np.pi / TEETH
CONTACT = 1.6          # double contact over 0.6 of the mesh period
ENTRY = 0.2371         # fraction of the period where the second pair enters (between rows)
TORQUES = np.array([800.0, 1000.0, 1200.0])


def stiffness(theta):
    """k(θ) [N/m]: 4e8 N/m single contact, ×1.75 double, ±5 % parabola in each zone."""
    u = np.mod(theta / SPAN - ENTRY, 1.0)
    double = u < CONTACT - 1.0
    local = np.where(double, u / (CONTACT - 1.0), (u - CONTACT + 1.0) / (2.0 - CONTACT))
    return 4e8 * np.where(double, 1.75, 1.0) * (1.0 + 0.05 * (1.0 - (2 * local - 1) ** 2))


def write_table(path: Path) -> None:
    angles = np.arange(POINTS) * SPAN / POINTS
    rows = ["torque_Nm,pinion_angle_deg,ste_m"]
    for torque in (600.0, 1000.0, 1400.0):
        ste = torque / (RADIUS * stiffness(angles))
        rows += [f"{torque:.17g},{np.degrees(a):.17g},{s:.17g}" for a, s in zip(angles, ste,
                                                                             strict=True)]
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")


def main() -> None:
    jumps = np.array([ENTRY, ENTRY + CONTACT - 1.0]) * SPAN
    exact = piecewise_lines(lambda t: stiffness(t)[None], jumps, SPAN, 5).amplitudes[0]
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "pe.csv"
        write_table(path)
        tables = {kind: read_ste_table(path, TEETH, interpolation=kind)
                  for kind in ("linear", "spline")}
    spline_lines = piecewise_lines(
        lambda t: central_difference_stiffness(TORQUES, interpolate_ste(tables["spline"],
                                                                        TORQUES, t),
                                               RADIUS)[None],
        breakpoints(tables["spline"]), SPAN, 5).amplitudes[0]
    print(f"potential-energy-like table, {POINTS} angles per mesh period; error of the "
          "stiffness lines, %, against the spline interpolant's exact lines (former way) and "
          "against the continuous stiffness (the table's own resolution)")
    print(f"{'method':>16} " + " ".join(f"{'order ' + str(n):>9}" for n in range(1, 5))
          + "   convergence  nodes/period  seconds")
    for n_points in (128, 256, 1024, 4096):
        angles = np.arange(n_points) * SPAN / n_points
        ste = interpolate_ste(tables["spline"], TORQUES, angles)
        _, lines = line_amplitudes(central_difference_stiffness(TORQUES, ste, RADIUS))
        error = np.abs(lines[1:5] / spline_lines[1:5] - 1) * 100
        print(f"{'spline/DFT ' + str(n_points):>16} " + " ".join(f"{e:9.4f}" for e in error))
    for kind, table in tables.items():
        started = time.perf_counter()
        result = piecewise_lines(
            lambda t, table=table: central_difference_stiffness(
                TORQUES, interpolate_ste(table, TORQUES, t), RADIUS)[None],
            breakpoints(table), SPAN, 65)
        seconds = time.perf_counter() - started
        error = np.abs(result.amplitudes[0, 1:5] / exact[1:5] - 1) * 100
        print(f"{kind + '/exact':>16} " + " ".join(f"{e:9.4f}" for e in error)
              + f"   {result.convergence:11.2e}  {result.nodes:12d}  {seconds:7.3f}"
              + "  (against the continuous stiffness)")
    print("smooth table with few angles: error of the interpolant's stiffness lines, %")
    for points in (24, 48):
        angles = np.arange(points) * SPAN / points
        rows = ["torque_Nm,pinion_angle_deg,ste_m"]
        for torque in (600.0, 1000.0, 1400.0):
            ste = torque / (RADIUS * smooth(angles))
            rows += [f"{torque:.17g},{np.degrees(a):.17g},{v:.17g}"
                     for a, v in zip(angles, ste, strict=True)]
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / "smooth.csv"
            path.write_text("\n".join(rows) + "\n", encoding="utf-8")
            for kind in ("linear", "spline"):
                table = read_ste_table(path, TEETH, interpolation=kind)
                result = piecewise_lines(
                    lambda t, table=table: central_difference_stiffness(
                        TORQUES, interpolate_ste(table, TORQUES, t), RADIUS)[None],
                    breakpoints(table), SPAN, 5)
                error = np.abs(result.amplitudes[0, 1:5] / SMOOTH_LINES - 1) * 100
                print(f"{kind + ' ' + str(points):>16} " + " ".join(f"{e:9.4f}" for e in error))


#: exact lines X_1 … X_4 of :func:`smooth` (a sin φ = Re(−i a e^{iφ})).
SMOOTH_LINES = -1j * 4e8 * np.array([0.1, 0.05, 0.03, 0.02])


def smooth(theta):
    phase = TEETH * theta
    return 4e8 * (1 + 0.1 * np.sin(phase) + 0.05 * np.sin(2 * phase) + 0.03 * np.sin(3 * phase)
                  + 0.02 * np.sin(4 * phase))


if __name__ == "__main__":
    main()
