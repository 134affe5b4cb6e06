"""The ste and stiffness stages with the analytic tooth-contact model (default study, case
``designed``)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import ste_slice


@pytest.fixture(scope="module")
def study():
    return prepare_study(load_yaml(DEFAULT_CONFIG_PATH),
                             DEFAULT_CONFIG_PATH.parent)


@pytest.fixture(scope="module")
def designed(study):
    case = study.case("designed")
    return {m: (compute_ste(piece := ste_slice(case, m, "955")), piece) for m in case.meshes}


def test_designed_stiffness_is_consistent_with_the_synthetic_cases(study, designed):
    """The computed mean stiffness lies within a factor 2 of the synthetic cases' k̄
    (ISO 6336-1 method C estimates), as the issue asks."""
    synthetic = study.case("optimal").config["meshes"]
    for mesh, (ste, _) in designed.items():
        k = float(compute_stiffness(ste)["mean_mesh_stiffness"])
        ratio = k / synthetic[mesh]["excitation"]["mean_stiffness"]
        assert 0.5 < ratio < 2.0, (mesh, k)


def test_tooth_pair_loads_sum_to_the_transmitted_load(designed):
    """Equilibrium: at every angle and torque the pair loads sum to W = T₁ / r (1e-9)."""
    for ste, _ in designed.values():
        total = ste["tooth_pair_load"].values.sum(axis=-1)
        expected = ste["normal_load"].values[:, None] * np.ones_like(total)
        np.testing.assert_allclose(total, expected, rtol=1e-9)
        assert np.all(ste["tooth_pair_load"].values >= -1e-9 * expected.max())


def test_analytic_ste_is_not_linear_in_torque(designed):
    """The paper: STE is not linear with load (Hertzian contact, relief): the central
    second difference of STE over torque is not zero."""
    ste, _ = designed["spur"]
    values = ste["ste"].values
    curvature = values[2] - 2 * values[1] + values[0]
    assert np.abs(curvature).max() > 1e-4 * np.abs(values[1]).max()


def test_pitch_error_gives_shaft_order_harmonics(study):
    """With a pitch error the signal covers one pinion revolution and the stiffness stage
    gives lines at shaft orders (mesh order 1/z₁); without it, only whole mesh orders."""
    case = study.case("designed")
    piece = copy.deepcopy(ste_slice(case, "spur", "955"))
    piece["ste_settings"]["points_per_period"] = 32
    errors = [0.0] * 31
    errors[0] = 5e-6
    driver = piece["mesh_config"]["excitation"]["modifications"]["driver"]
    driver["pitch_errors"] = errors
    driver["runout"] = 0.0       # the case's own runout would also span a revolution
    ste = compute_ste(piece)
    assert ste.attrs["mesh_periods"] == 31
    assert float(ste["angle_span"]) == pytest.approx(2 * np.pi)
    lines = compute_stiffness(ste)["ste_harmonic"]
    assert lines["order"].values[1] == pytest.approx(1 / 31)
    assert abs(complex(lines.sel(order=1 / 31, method="nearest"))) > 1e-8
    errors[0] = 0.0  # no error: one mesh period, whole mesh orders only
    plain = compute_ste(piece)
    assert plain.attrs["mesh_periods"] == 1
    orders = compute_stiffness(plain)["ste_harmonic"]["order"].values
    np.testing.assert_allclose(orders, np.round(orders), atol=1e-12)


def test_iso_stiffness_is_reported_beside_the_analytic_value(designed):
    """ISO 6336-1 gives the order of magnitude (docs/validation.md §5): the analytic mean stiffness
    of the spur pair lies within 0.5–1.2 × c_γα b, and both ISO values are in the file with
    c′ b < c_γα b (ε_α > 1)."""
    ste, _ = designed["spur"]
    result = compute_stiffness(ste)
    iso = float(result["iso_mesh_stiffness"])
    assert 0.5 < float(result["mean_mesh_stiffness"]) / iso < 1.2
    assert 0 < float(result["iso_single_stiffness"]) < iso
    assert "iso_mesh_stiffness" not in designed["bevel"][0]
