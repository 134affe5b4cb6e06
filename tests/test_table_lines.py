"""Fourier lines of tabulated and synthetic excitation from the excitation's own STE function
(pipeline.excitation.lines, pipeline.signal.fourier.piecewise_lines), not from the stored
samples."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
import xarray as xr
from scipy.integrate import quad

from pipeline.config.load import load_yaml
from pipeline.excitation.lines import ExcitationLineError, mesh_lines
from pipeline.excitation.table import breakpoints, interpolate_ste, read_ste_table
from pipeline.signal.fourier import piecewise_lines, sampled_line_convergence
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import FOURIER_FROM_SAMPLES, compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import ste_slice
from pipeline.study.ste_inputs import measuring_geometry

from support import DEFAULT_CONFIG

K1, K2 = 4.0e8, 6.5e8                  # N/m, the two stiffness levels of the square wave
DUTY = (3.0 - math.sqrt(5.0)) / 2.0    # golden-section duty: no line 1–40 vanishes
START = 0.1234                         # first jump, fraction of the mesh period


@pytest.fixture(scope="module")
def piece():
    study = prepare_study(load_yaml(DEFAULT_CONFIG), DEFAULT_CONFIG.parent)
    case = study.case("optimal")
    return ste_slice(case, "spur", case.torque_labels[-1])


def _square(theta, span):
    return np.where(np.mod(theta - START * span, span) < DUTY * span, K2, K1)


def _square_table(path, piece, points=1000):
    """A linear-mesh STE table, STE = T / (r k(θ)), of the square-wave stiffness: ``points``
    angles per mesh period plus the two jumps, each written as two rows at one angle."""
    geom = measuring_geometry(piece)
    span = 2 * np.pi / geom.driver_teeth
    radius = geom.measuring_radius
    jumps = [(START * span, K1, K2), ((START + DUTY) * span, K2, K1)]
    rows = ["torque_Nm,pinion_angle_deg,ste_m"]
    for torque in piece["driver_torque"] * np.array([0.9, 1.0, 1.1]):
        entries = [(a, torque / (radius * _square(a, span)))
                   for a in np.arange(points) * span / points]
        for angle, before, after in jumps:
            entries += [(angle, torque / (radius * before)), (angle, torque / (radius * after))]
        entries.sort(key=lambda e: e[0])  # stable: a jump keeps "before" first
        rows += [f"{torque:.17g},{math.degrees(a):.17g},{s:.17g}" for a, s in entries]
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")
    return span, radius


def _table_piece(piece, points_per_period, interpolation="linear"):
    out = copy.deepcopy(piece)
    out["ste_settings"]["points_per_period"] = points_per_period
    out["mesh_config"]["excitation"] = {"method": "table", "file": "t.csv",
                                        "angle_span": "mesh_period",
                                        "interpolation": interpolation}
    return out


def _square_lines(low, high, orders):
    """Closed form, one-sided peak amplitudes X_n = 2 c_n of x = high on the mesh phase
    φ ∈ [φ₀, φ₀ + 2πd), low elsewhere (φ₀ = 2π START, d = DUTY):
    c_n = (high − low) e^{−inφ₀} (1 − e^{−2πind}) / (2πin)
        = (high − low) e^{−inφ₀} e^{−iπnd} sin(πnd) / (πn)."""
    n = np.asarray(orders, dtype=float)
    return (2 * (high - low) * np.exp(-1j * n * (2 * np.pi * START + np.pi * DUTY))
            * np.sin(np.pi * n * DUTY) / (np.pi * n))


@pytest.mark.parametrize("interpolation", ["spline", "linear"])
@pytest.mark.parametrize("points_per_period", [16, 128, 1000])
def test_square_wave_table_lines_match_closed_form(tmp_path, piece, points_per_period,
                                                   interpolation):
    """Closed form (Fourier series of a rectangular pulse train, derivation in _square_lines):
    lines 1–40 of the stiffness and of the loaded STE of a square-wave stiffness table (1,000
    angles per mesh period and two jumps, linear-mesh STE) to 1e-6 relative each, and the
    mean to 1e-9, whatever ste.points_per_period (16 samples would alias them by tens of %)
    and with either interpolant (both hold marked jumps exactly)."""
    _square_table(tmp_path / "t.csv", piece)
    result = compute_stiffness(compute_ste(_table_piece(piece, points_per_period,
                                                        interpolation),
                                           str(tmp_path / "t.csv")))
    orders = result["order"].values
    assert orders[-1] >= 64 and result["pinion_angle"].size == points_per_period
    k_lines = result["mesh_stiffness_harmonic"].values
    n = np.arange(1, 41)
    np.testing.assert_allclose(k_lines[n], _square_lines(K1, K2, n), rtol=1e-6)
    assert k_lines[0].real == pytest.approx(K1 + DUTY * (K2 - K1), rel=1e-9)
    assert float(result["mean_mesh_stiffness"]) == pytest.approx(K1 + DUTY * (K2 - K1), rel=1e-9)
    load = piece["driver_torque"] / float(result["measuring_radius"])
    np.testing.assert_allclose(result["ste_harmonic"].values[n],
                               _square_lines(load / K1, load / K2, n), rtol=1e-6)
    assert float(result["fourier_convergence"]) < 1e-8
    assert result.attrs["fourier_method"].startswith("quadrature")
    assert result["fourier_convergence"].attrs["units"] == "1"


def _ramp_table(path, teeth, seed=3):
    """A table with non-uniform angles, one jump and steep ramps: STE = e(θ) + T c(θ) with
    random nodal values (two torque levels, so linear in torque between them)."""
    rng = np.random.default_rng(seed)
    span = 360.0 / teeth
    angles = np.sort((np.arange(30) + rng.uniform(0.0, 0.3, 30)) * span / 30)
    angles[0] = 0.0
    angles = np.insert(angles, 12, angles[11])  # a jump at the 12th angle
    offset = 1e-6 * rng.normal(size=angles.size)
    slope = 1e-8 * (1.0 + 0.5 * rng.uniform(size=angles.size))
    rows = ["torque_Nm,pinion_angle_deg,ste_m"]
    for torque in (500.0, 1500.0):
        rows += [f"{torque},{a:.17g},{e + torque * c:.17g}"
                 for a, e, c in zip(angles, offset, slope, strict=True)]
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")


def _segments(x, y, span):
    """(start, end, value at start, value at end) of the pieces of a periodic piecewise-linear
    function with nodes x (a jump: x repeated, the value before it first), wrapping to x₀ + S."""
    xs, ys = np.append(x, x[0] + span), np.append(y, y[0])
    return [(xs[j], xs[j + 1], ys[j], ys[j + 1]) for j in range(x.size) if xs[j + 1] > xs[j]]


def _piecewise_linear_lines(pieces, span, orders):
    """Closed form of the lines of a periodic piecewise-linear function: with
    f'' = Σ_j (Δslope_j δ(θ − x_j) + J_j δ'(θ − x_j)) over its knots x_j (slope change Δslope_j,
    jump J_j) and c_n(f'') = (iω)² c_n(f), ω = 2πn/S,
    c_n = −(1/(S ω²)) Σ_j (Δslope_j + iω J_j) e^{−iω x_j},  X_n = 2 c_n."""
    slopes = [(fb - fa) / (b - a) for a, b, fa, fb in pieces]
    out = []
    for n in orders:
        omega = 2 * np.pi * n / span
        total = 0.0
        for i, (a, _, fa, _) in enumerate(pieces):
            jump = fa - pieces[i - 1][3]
            total += (slopes[i] - slopes[i - 1] + 1j * omega * jump) * np.exp(-1j * omega * a)
        out.append(-2 * total / (span * omega**2))
    return np.array(out)


def test_linear_interpolant_lines_match_closed_form_and_quadpack(tmp_path):
    """Two references for an irregular table with a jump and steep ramps (two torque levels,
    so the STE is linear in torque), lines 1–40: the STE lines at the middle torque against
    the closed form of a piecewise-linear function (_piecewise_linear_lines, 1e-9 of the
    largest line), and the stiffness lines, k = ΔT / (r ΔSTE) with ΔSTE linear on each piece
    (no elementary closed form), against QUADPACK's oscillatory-weight integration
    (scipy.integrate.quad, weights cos and sin, piece by piece; 1e-8 of the largest line).
    Both references use the table's rows, not the package's interpolation."""
    teeth, radius = 23, 0.05
    _ramp_table(tmp_path / "r.csv", teeth)
    table = read_ste_table(tmp_path / "r.csv", teeth, interpolation="linear")
    span = table.span
    torques = np.array([800.0, 1000.0, 1200.0])

    def evaluate(theta):
        ste = interpolate_ste(table, torques, theta)
        return np.stack([(torques[2] - torques[0]) / (radius * (ste[2] - ste[0])), ste[1]])

    lines = piecewise_lines(evaluate, breakpoints(table), span, 41)
    assert lines.converged and lines.convergence < 1e-9
    n = np.arange(1, 41)
    low, high = table.ste
    middle = _segments(table.angles[0], 0.5 * (low + high), span)
    expected = _piecewise_linear_lines(middle, span, n)
    assert np.abs(lines.amplitudes[1, 1:] - expected).max() < 1e-9 * np.abs(expected).max()
    # T ± 20 %: ΔSTE = 0.4 (STE(1500) − STE(500)) along each piece
    rise = _segments(table.angles[0], 0.4 * (high - low), span)
    reference = []
    for order in n[::3]:
        omega = 2 * np.pi * order / span
        c = 0.0
        for a, b, da, db in rise:
            def k(t, a=a, b=b, da=da, db=db):
                return 400.0 / (radius * (da + (db - da) * (t - a) / (b - a)))
            c += quad(k, a, b, weight="cos", wvar=omega, epsabs=1e-3, epsrel=1e-12)[0]
            c -= 1j * quad(k, a, b, weight="sin", wvar=omega, epsabs=1e-3, epsrel=1e-12)[0]
        reference.append(2 * c / span)
    scale = np.abs(lines.amplitudes[0, 1:]).max()
    assert np.abs(lines.amplitudes[0, n[::3]] - np.array(reference)).max() < 1e-8 * scale


def test_sampled_lines_report_their_convergence():
    """Second computation: the DFT lines of a band-limited signal equal those of every second
    sample (figure at rounding); a square wave's differ by O(1/N) (figure ≥ 1e-3 at N = 128),
    and so does the stiffness file of a result without lines from the excitation."""
    phase = 2 * np.pi * np.arange(128) / 128
    smooth = 1e8 * (1 + 0.1 * np.sin(3 * phase))
    assert sampled_line_convergence(smooth[None]) < 1e-12
    square = np.where(phase < 2.0, 6e8, 4e8)
    figure = sampled_line_convergence(square[None])
    assert 1e-3 < figure < 0.1
    angles = phase / 23
    ste = 1000.0 * np.array([[0.98], [1.0], [1.02]]) / (0.05 * square[None, :])
    ds = xr.Dataset(
        {"ste": (("driver_torque", "pinion_angle"), ste, {"units": "m"}),
         "normal_load": ("driver_torque", [19600.0, 20000.0, 20400.0], {"units": "N"}),
         **{name: ((), value) for name, value in (("measuring_radius", 0.05),
                                                   ("input_torque", 1000.0),
                                                   ("pinion_teeth", 23),
                                                   ("angle_span", 2 * np.pi / 23))}},
        coords={"driver_torque": [980.0, 1000.0, 1020.0], "pinion_angle": angles},
        attrs={"mesh": "m", "mesh_periods": 1},
    )
    result = compute_stiffness(ds)
    assert float(result["fourier_convergence"]) == pytest.approx(
        sampled_line_convergence(np.stack([result["mesh_stiffness"].values,
                                           result["ste"].values])), rel=1e-12)
    assert float(result["fourier_convergence"]) > 1e-3
    assert result.attrs["fourier_method"] == FOURIER_FROM_SAMPLES


def test_unconverged_quadrature_is_flagged():
    """A node limit below what the lines need gives converged = False and a figure above the
    tolerance (never a silent result)."""
    def evaluate(theta):
        return (1.0 / (1.0001 + np.sin(theta)))[None]  # nearly singular: slow convergence

    lines = piecewise_lines(evaluate, [], 2 * np.pi, 9, tolerance=1e-12, max_nodes=200)
    assert not lines.converged and lines.convergence > 1e-12


def test_revolution_table_gives_the_mesh_period_lines(tmp_path, piece):
    """Second computation: a square-wave table over one pinion revolution (the mesh-period
    pattern repeated z₁ times, 40 rows per period) has the closed-form lines at whole mesh
    orders and nothing (1e-9 of the largest line) at the shaft orders between them."""
    geom = measuring_geometry(piece)
    z1 = geom.driver_teeth
    span = 2 * np.pi / z1
    radius = geom.measuring_radius
    rows = ["torque_Nm,pinion_angle_deg,ste_m"]
    for torque in piece["driver_torque"] * np.array([0.9, 1.0, 1.1]):
        entries = []
        for p in range(z1):
            base = p * span
            entries += [(base + a, torque / (radius * _square(a, span)))
                        for a in np.arange(40) * span / 40]
            for frac, before, after in ((START, K1, K2), (START + DUTY, K2, K1)):
                entries += [(base + frac * span, torque / (radius * before)),
                            (base + frac * span, torque / (radius * after))]
        entries.sort(key=lambda e: e[0])
        rows += [f"{torque:.17g},{math.degrees(a):.17g},{s:.17g}" for a, s in entries]
    (tmp_path / "t.csv").write_text("\n".join(rows) + "\n", encoding="utf-8")
    table_piece = _table_piece(piece, 16)
    table_piece["mesh_config"]["excitation"]["angle_span"] = "revolution"
    result = compute_stiffness(compute_ste(table_piece, str(tmp_path / "t.csv")))
    lines = result["mesh_stiffness_harmonic"]
    orders = lines["order"].values
    assert result.attrs["mesh_periods"] == z1 and orders[1] == pytest.approx(1 / z1)
    n = np.arange(1, 41)
    np.testing.assert_allclose(lines.sel(order=n.astype(float)).values,
                               _square_lines(K1, K2, n), rtol=1e-6)
    shaft = ~np.isclose(orders, np.round(orders))
    assert np.abs(lines.values[shaft]).max() < 1e-9 * abs(_square_lines(K1, K2, [1])[0])


def test_stiffness_not_positive_between_rows_is_reported():
    """An STE function that stops growing with torque at some angle is refused with the
    angle, not integrated into the lines."""
    torques = np.array([980.0, 1000.0, 1020.0])

    def ste_at(theta):
        rise = np.where(np.abs(theta - 0.1) < 0.01, -1.0, 1.0)
        return 1e-9 * torques[:, None] * (1.0 + 0.01 * rise[None, :] * torques[:, None])

    with pytest.raises(ExcitationLineError, match="does not grow with torque at pinion angle"):
        mesh_lines(ste_at, torques, 0.05, [], 0.27, 33)
