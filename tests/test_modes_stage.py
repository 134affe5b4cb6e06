"""The modes stage on the default study: mean-system modes, indicators, critical speeds."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.fem.static import mesh_frequency_per_rpm
from pipeline.modal.eigen import band_top
from pipeline.stages.basis import compute_basis
from pipeline.stages.model import compute_model, stored_drive_train
from pipeline.stages.modes import compute_modes
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import basis_slice, modes_slice, ste_slice

from support import basis_of


@pytest.fixture(scope="module")
def optimal():
    study = prepare_study(load_yaml(DEFAULT_CONFIG_PATH),
                              DEFAULT_CONFIG_PATH.parent)
    case = study.case("optimal")
    return case, {m: compute_stiffness(compute_ste(ste_slice(case, m, "955")))
                  for m in case.meshes}


@pytest.fixture(scope="module")
def modes(optimal):
    case, stiffness = optimal
    model = compute_model(case.config, stiffness, 955.0, case.name)
    basis = basis_of(case, "955", model)
    piece = modes_slice(case, "955")
    piece["modal"]["campbell_speeds_rpm"] = list(np.linspace(0.0, 7000.0, 15))
    return model, compute_modes(piece, model, basis), piece, basis


def test_modes_cover_the_default_frequency_limit(modes):
    """Default limit: 2 × solver.harmonics × the highest mesh frequency of the sweep."""
    model, ds, piece, basis = modes
    # independent of the stage: 31 teeth on the input shaft, 23 on the intermediate shaft,
    # which turns at 31/65 of the input speed (config/config.yaml)
    np.testing.assert_allclose(ds["mesh_frequency_per_rpm"].values,
                               [31 / 60, 23 * 31 / 65 / 60], rtol=1e-12)
    fe_max = float(ds["mesh_frequency_per_rpm"].max()) * 6300.0
    limit = 2 * piece["harmonics"] * fe_max
    assert ds.attrs["frequency_limit_hz"] == pytest.approx(limit)
    assert float(ds["mean_natural_frequency"].max()) <= limit
    assert ds.sizes["rigid_mode"] == 1


def test_one_mesh_frequency_and_band_rule_for_every_stage(modes, optimal):
    """Second method / consistency: fe/N = z₁|r|/60 from ``fem.static.mesh_frequency_per_rpm``
    on the model file's pinion teeth and shaft speed ratios equals, to the last bit, what the
    modes file stores, and ``modal.eigen.band_top`` gives both the modes stage's frequency limit
    (sweep top 6300 rpm) and the basis stage's band (sweep top quantised to 7000 rpm, the
    basis slice's ``band``: modes and damping fit), exactly; the modes file's modes are the
    basis file's (bit for bit), the modes the response stage uses."""
    model, ds, piece, basis = modes
    built = stored_drive_train(model)
    ratios = dict(zip(model["shaft"].values.tolist(), model["shaft_speed_ratio"].values.tolist(),
                      strict=True))
    per_rpm = mesh_frequency_per_rpm(built.model, ratios, model["pinion_teeth"].values)
    np.testing.assert_array_equal(per_rpm, ds["mesh_frequency_per_rpm"].values)
    assert ds.attrs["frequency_limit_hz"] == band_top(piece["harmonics"], per_rpm, 6300.0)
    band = basis_slice(optimal[0], "955")["band"]
    assert band["top_speed_rpm"] == 7000.0 and band["max_frequency"] is None
    assert basis.attrs["damping_fit_band"] == band_top(band["harmonics"], per_rpm, 7000.0)
    assert basis.attrs["band_top"] == basis.attrs["damping_fit_band"]
    kept = ds.sizes["mode"]
    np.testing.assert_array_equal(ds["mean_natural_frequency"].values,
                                  basis["natural_frequency"].values[:kept])
    np.testing.assert_array_equal(ds["mode_shape"].values, basis["mode_shape"].values[:, :kept])
    assert band_top(piece["harmonics"], per_rpm, 6300.0, max_frequency=1234.0) == 1234.0


def test_mesh_energy_ratios_nearly_sum_to_one(modes):
    """Identity (docs/modes.md §2): Σ_j ρ_j,m = k̄ D K̄⁺ Dᵀ = 1 for a train free in torsion; the
    kept modes (up to the limit) carry all but a small residual (< 1e-2)."""
    _, ds, _, _ = modes
    sums = ds["mesh_ratio_sum"].values
    assert np.all(sums <= 1.0 + 1e-9) and np.all(sums > 0.99)


def test_critical_speed_table_is_consistent(modes):
    """Each crossing satisfies h fe_m(N) = f (1e-6 relative), lies in the sweep and the table
    is ranked by decreasing mesh energy ratio."""
    _, ds, _, _ = modes
    assert ds.sizes["critical"] > 0
    per_rpm = dict(zip(ds["mesh"].values, ds["mesh_frequency_per_rpm"].values, strict=True))
    for i in range(ds.sizes["critical"]):
        fe = per_rpm[str(ds["critical_mesh"].values[i])] * float(ds["critical_speed"][i])
        assert int(ds["critical_harmonic"][i]) * fe == pytest.approx(
            float(ds["critical_frequency"][i]), rel=1e-6)
        assert 4000.0 <= float(ds["critical_speed"][i]) <= 6300.0
    rho = ds["critical_mesh_energy_ratio"].values
    assert np.all(np.diff(rho) <= 1e-12)


def test_default_speed_grid_resolves_every_critical_speed(modes, optimal):
    """Property of the default study (issue #13): every critical speed of the table within the
    sweep lies within 10 rpm of a speed the response stage computes (the blocks of
    operating.speeds_rpm)."""
    _, ds, _, _ = modes
    case, _ = optimal
    grid = np.concatenate([b.speeds_rpm for b in case.speed_blocks])
    crit = ds["critical_speed"].values
    crit = crit[(crit >= grid.min()) & (crit <= grid.max())]
    assert crit.size > 0
    gap = np.abs(crit[:, None] - grid[None, :]).min(axis=1)
    assert gap.max() <= 10.0 + 1e-9, dict(zip(crit.tolist(), gap.tolist(), strict=True))


def test_mode_shapes_are_mass_normalised(modes):
    """φᵀ M φ = I for the stored shapes, with M from the model file (1e-8)."""
    import scipy.sparse as sp

    model, ds, _, _ = modes
    n = model.sizes["dof"]
    mass = sp.coo_matrix((model["mass_value"].values, (model["mass_row"].values,
                                                       model["mass_col"].values)), shape=(n, n))
    phi = ds["mode_shape"].values
    np.testing.assert_allclose(phi.T @ (mass @ phi), np.eye(phi.shape[1]), atol=1e-8)


def test_campbell_tracks_have_their_own_dimension(modes, optimal):
    """The Campbell variables live on ``track`` (tracked complex modes, fewer than the mean
    modes: up to the top harmonic line of the table), and each crossing names both its
    track and the mean-system mode with the largest share of it; with strong stiffness-
    proportional damping (overdamped high modes drop out of the tracking) the stage still
    writes a consistent file."""
    model, ds, piece, basis = modes
    assert 0 < ds.sizes["track"] < ds.sizes["mode"]
    assert ds["natural_frequency"].dims == ("speed", "track")
    top = 1.05 * piece["modal"]["harmonics"] * float(ds["mesh_frequency_per_rpm"].max()) * 6300
    assert float(ds["natural_frequency"].isel(speed=0).max()) <= top
    modes_of = ds["tracked_mean_mode"].values
    for i in range(ds.sizes["critical"]):
        track = int(ds["critical_track"][i])
        assert int(ds["critical_mode"][i]) in modes_of[:, track]
    # the damping comes from the basis file: the basis stage rerun with the strong damping
    case = optimal[0]
    strong = basis_slice(case, "955")
    strong["damping"]["rayleigh_stiffness"] = 2e-5
    damped = compute_basis(strong, model)
    assert np.all(damped["damping_stiffness_coefficient"].values >= 2e-5)
    again = compute_modes(piece, model, damped)
    assert again.sizes["track"] <= again.sizes["mode"]
    assert np.all(np.isfinite(again["natural_frequency"].isel(speed=0).values))
