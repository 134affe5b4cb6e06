"""The synthetic STE chain: ste → stiffness recovers the input stiffness
(docs/excitation.md §3.1)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pipeline.config.load import load_yaml
from pipeline.excitation.synthetic import linear_mesh_ste, synthetic_stiffness
from pipeline.signal.fourier import line_amplitudes, synthesize
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import (
    StiffnessError,
    central_difference_stiffness,
    compute_stiffness,
)
from pipeline.study.cases import prepare_study
from pipeline.study.slices import ste_slice
from pipeline.study.ste_inputs import measuring_geometry

from support import DEFAULT_CONFIG


@pytest.fixture(scope="module")
def study():
    return prepare_study(load_yaml(DEFAULT_CONFIG), DEFAULT_CONFIG.parent)


@pytest.mark.parametrize("case", ["optimal", "realistic"])
@pytest.mark.parametrize("mesh", ["spur", "bevel"])
def test_synthetic_chain_recovers_input_stiffness(study, case, mesh):
    """Closed form: for a linear mesh δ_s = W/k(θ), so ∂W/∂δ_s = k(θ) exactly (1e-9 rel.)."""
    c = study.case(case)
    piece = ste_slice(c, mesh, c.torque_labels[-1])
    result = compute_stiffness(compute_ste(piece))
    excitation = c.config["meshes"][mesh]["excitation"]
    angles = result["pinion_angle"].values
    teeth = c.config["gears"][c.config["meshes"][mesh]["driver"]]["teeth"]
    expected = synthetic_stiffness(
        teeth * angles, excitation["mean_stiffness"],
        [h["order"] for h in excitation["harmonics"]],
        [h["amplitude"] for h in excitation["harmonics"]],
        [math.radians(h.get("phase_deg", 0.0)) for h in excitation["harmonics"]],
    )
    np.testing.assert_allclose(result["mesh_stiffness"].values, expected, rtol=1e-9)
    # the loaded STE at T is W / k with W = T1 / r
    load = piece["driver_torque"] / float(result["measuring_radius"])
    np.testing.assert_allclose(result["ste"].values, load / expected, rtol=1e-12)
    assert float(result["normal_load"]) == pytest.approx(load, rel=1e-12)


def test_synthetic_harmonics_match_configured_amplitudes(study):
    """Closed form: a sin(hφ + φ_h) = Re(−i a e^{iφ_h} e^{ihφ}), so X_h = −i a k̄ e^{iφ_h}."""
    c = study.case("realistic")
    piece = ste_slice(c, "bevel", c.torque_labels[0])
    result = compute_stiffness(compute_ste(piece))
    lines = result["mesh_stiffness_harmonic"]
    excitation = c.config["meshes"]["bevel"]["excitation"]
    k_mean = excitation["mean_stiffness"]
    assert complex(lines.sel(order=0)) == pytest.approx(k_mean, rel=1e-12)
    for h in excitation["harmonics"]:
        expected = -1j * h["amplitude"] * k_mean * np.exp(1j * math.radians(h["phase_deg"]))
        assert abs(complex(lines.sel(order=h["order"])) - expected) < 1e-9 * k_mean
    others = [o for o in lines["order"].values if o not in (0, 1, 2, 3)]
    assert np.abs(lines.sel(order=others).values).max() < 1e-9 * k_mean
    assert float(result["fourier_convergence"]) < 1e-9
    assert result.attrs["fourier_method"].startswith("quadrature")


def test_synthetic_ste_lines_do_not_depend_on_the_grid(study):
    """Closed form: with k = k̄ (1 + a sin(φ + φ₁)), the Poisson kernel
    1 + 2 Σ rⁿ cos nψ = (1 − r²)/(1 − 2r cos ψ + r²) with r = (√(1 − a²) − 1)/a gives
    1/(1 + a cos ψ) = (1 + 2 Σ rⁿ cos nψ)/√(1 − a²), so the STE δ = W/k has the lines
    X_n = (W/k̄) 2 rⁿ e^{in(φ₁ − π/2)} / √(1 − a²): mesh orders 0–40 to 1e-9 of the largest
    line from 16 points per mesh period (their DFT would hold 8 orders, aliased by rⁿ⁻¹⁶)."""
    c = study.case("optimal")
    piece = ste_slice(c, "spur", c.torque_labels[0])
    a, phi, k_mean = 0.6, math.radians(30.0), 5e8
    piece["mesh_config"]["excitation"] = {
        "method": "synthetic", "mean_stiffness": k_mean, "waveform": "sine",
        "harmonics": [{"order": 1, "amplitude": a, "phase_deg": 30.0}]}
    piece["ste_settings"]["points_per_period"] = 16
    result = compute_stiffness(compute_ste(piece))
    load = float(result["normal_load"])
    n = np.arange(41)
    r = (math.sqrt(1 - a * a) - 1) / a
    expected = load / k_mean * np.where(n > 0, 2.0, 1.0) * r**n * np.exp(1j * n * (phi - np.pi / 2))
    expected /= math.sqrt(1 - a * a)
    lines = result["ste_harmonic"].values[:41]
    assert np.abs(lines - expected).max() < 1e-9 * abs(expected[1])


def test_fourier_series_reproduces_signal():
    """Second computation: the one-sided series summed back gives the samples (1e-12)."""
    rng = np.random.default_rng(1)
    for n, periods in ((64, 1), (63, 1), (96, 3)):
        phase = 2 * np.pi * periods * np.arange(n) / n
        signal = rng.normal(size=n)
        orders, lines = line_amplitudes(signal, periods)
        np.testing.assert_allclose(synthesize(orders, lines, phase), signal, atol=1e-12)
        assert orders[1] == pytest.approx(1.0 / periods)


def test_bevel_measuring_radius_is_mean_radius(study):
    """Closed form: the bevel STE is measured at rm₁ = R_m sin δ₁ (eq. 3, ISO 23509)."""
    c = study.case("optimal")
    geom = measuring_geometry(ste_slice(c, "bevel", "955"))
    z1, z2, m, b = 23, 71, 0.005, 0.038
    delta1 = math.atan(z1 / z2)
    outer_cone = 0.5 * z1 * m / math.sin(delta1)
    assert geom.measuring_radius == pytest.approx((outer_cone - b / 2) * math.sin(delta1),
                                                  rel=1e-12)
    spur = measuring_geometry(ste_slice(c, "spur", "955"))
    assert spur.measuring_radius == pytest.approx(31 * 0.0035 / 2 * math.cos(math.radians(20)),
                                                  rel=1e-12)


def test_driver_torque_carried_through_the_train(study):
    """Equilibrium without losses: the bevel pinion carries T · z_wheel/z_pinion of the spur."""
    c = study.case("optimal")
    piece = ste_slice(c, "bevel", "750")
    assert piece["driver_torque"] == pytest.approx(750.0 * 65 / 31, rel=1e-12)


def test_non_positive_stiffness_is_reported():
    """STE that does not grow with torque must not give a silent negative stiffness."""
    torques = np.array([90.0, 100.0, 110.0])
    ste = np.array([[1e-6, 1e-6], [1e-6, 1.1e-6], [1e-6, 1.2e-6]])
    k = central_difference_stiffness(torques, ste, 0.05)
    assert not np.isfinite(k[0]) or k[0] <= 0
    import xarray as xr

    ds = xr.Dataset(
        {"ste": (("driver_torque", "pinion_angle"), ste), "measuring_radius": 0.05,
         "normal_load": ("driver_torque", torques / 0.05), "input_torque": 100.0,
         "pinion_teeth": 20, "angle_span": 2 * np.pi / 20},
        coords={"driver_torque": torques, "pinion_angle": [0.0, 0.1]},
        attrs={"mesh": "m1"},
    )
    with pytest.raises(StiffnessError, match="does not grow with torque"):
        compute_stiffness(ds)


def test_linear_mesh_ste_refuses_non_positive_stiffness():
    with pytest.raises(ValueError, match="positive"):
        linear_mesh_ste(1.0, np.array([1.0, 0.0]))
