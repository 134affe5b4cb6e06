"""Choice of the tracked Campbell modes (``modal.track_energy_ratio``) and their projected
basis (pipeline.modal.campbell: gyroscopic_shift, frequency_bands, tracked_modes, campbell with
``modes``)."""

from __future__ import annotations

import numpy as np

from pipeline.fem.assembly import assemble
from pipeline.fem.examples import gear_chain
from pipeline.modal.campbell import (
    BASIS_FACTOR,
    ReducedModel,
    campbell,
    frequency_bands,
    gyroscopic_shift,
    project,
    shaft_speeds,
    speed_ratios,
    tracked_modes,
)
from pipeline.modal.eigen import mean_modes
from pipeline.modal.indicators import mode_indicators


def test_gyroscopic_shift_of_a_degenerate_pair_is_exact():
    """Closed form: two modes at ω coupled by g (λ² + ω² ± iλg) whirl at √(ω² + g²/4) ± g/2;
    the estimate of the move of either is √(ω² + g²/4) + g/2 − ω (to 1e-12)."""
    w, g = 2 * np.pi * 500.0, 300.0
    skew = np.array([[0.0, 1.0], [-1.0, 0.0]])
    reduced = ReducedModel(omega2=np.array([w**2, w**2]), stiffness=np.diag([w**2, w**2]),
                           damping=np.zeros((2, 2)), gyroscopic={"s": skew},
                           mesh_shapes=np.zeros((1, 2)), shapes=np.eye(2),
                           mesh_stiffness=np.ones(1))
    expected = (np.sqrt(w**2 + g**2 / 4) + g / 2 - w) / (2 * np.pi)
    np.testing.assert_allclose(gyroscopic_shift(reduced, {"s": g}), [expected, expected],
                               rtol=1e-12)
    np.testing.assert_array_equal(gyroscopic_shift(reduced, {"s": 0.0}), [0.0, 0.0])


def test_tracked_modes_need_a_crossable_line_and_the_energy_ratio():
    """Invariant: a mode is kept iff its band meets h·fe_m over the sweep with ρ_j,m ≥ the
    threshold in that same mesh; none qualifying keeps the crossable mode of largest ρ."""
    f = np.array([100.0, 1000.0, 2500.0, 5000.0])
    bands = (0.99 * f, 1.01 * f)
    rho = np.array([[0.5, 0.0], [0.2, 0.0], [0.0, 0.3], [0.5, 0.5]])
    # mesh 0: fe = 1 Hz/rpm, mesh 1: 0.5 Hz/rpm; sweep 900–1100 rpm; h = 1, 2
    per_rpm = np.array([1.0, 0.5])
    got = tracked_modes(bands, rho, per_rpm, (900.0, 1100.0), (1, 2), 0.01)
    # mode 0: no line near 100 Hz; mode 1: fe_0 crosses (ρ 0.2); mode 2: 2·fe_0 reaches only
    # 2200 Hz and mesh 1 (ρ 0.3) only 1100 Hz; mode 3: above every line
    np.testing.assert_array_equal(got, [1])
    # up to 2600 rpm: fe_0 reaches mode 2 (ρ_2,0 = 0) but 2·fe_1 too (ρ_2,1 = 0.3), and
    # 2·fe_0 mode 3
    np.testing.assert_array_equal(tracked_modes(bands, rho, per_rpm, (900.0, 2600.0), (1, 2),
                                                0.01), [1, 2, 3])
    np.testing.assert_array_equal(tracked_modes(bands, rho, per_rpm, (900.0, 1100.0), (1, 2),
                                                0.25), [1])
    np.testing.assert_array_equal(tracked_modes(bands, rho, per_rpm, (900.0, 1100.0), (1, 2),
                                                0.9), [1])  # fallback: crossable, largest ρ


def test_tracked_campbell_matches_the_tracks_of_every_mode():
    """Second method: tracking only chosen modes on the basis up to BASIS_FACTOR × their top
    gives the same tracks as the diagram of every mode on the whole basis (frequencies to
    1e-4 relative, the truncation of the narrower basis; same mean modes)."""
    model, info = gear_chain(2, 24)
    sysm = assemble(model, rayleigh_mass=5.0, rayleigh_stiffness=1e-6)
    basis = mean_modes(sysm, model=model, frequency_limit=20e3)
    ratios = speed_ratios(model, basis, info["input"])
    speeds = np.linspace(0.0, 20000.0, 21)
    everything = campbell(sysm, model, basis, speeds, ratios, frequency_limit=8e3)
    ind = mode_indicators(basis, sysm, model)
    low = np.flatnonzero(basis.frequencies < 2e3)
    chosen = np.sort(low[np.argsort(-ind.mesh_ratio[low].max(axis=1))[:3]])
    bands = frequency_bands(basis, project(basis, sysm), shaft_speeds(ratios, speeds[-1]))
    assert np.all(bands[0][chosen] < basis.frequencies[chosen])
    assert BASIS_FACTOR * bands[1][chosen].max() < 0.5 * basis.frequencies[-1]
    few = campbell(sysm, model, basis, speeds, ratios, modes=chosen,
                   tracked_top=float(bands[1][chosen].max()))
    assert few.frequencies.shape == (speeds.size, chosen.size)
    for t, j in enumerate(chosen):
        track = int(np.flatnonzero(everything.mean_mode[0] == j)[0])
        np.testing.assert_array_equal(few.mean_mode[:, t], everything.mean_mode[:, track])
        np.testing.assert_allclose(few.frequencies[:, t], everything.frequencies[:, track],
                                   rtol=1e-4)


def test_near_modes_equal_the_dense_state_space_solution():
    """Second method: the shift-invert Rayleigh–Ritz modes near three shifts equal the dense
    eigen-solution of the same projected model (eigenvalues to 1e-9 relative, shapes MAC
    > 1 − 1e-9), with the residual below the 1e-9 tolerance."""
    from pipeline.modal.campbell import mac_matrix, near_modes, projected_modes

    model, info = gear_chain(2, 24)
    sysm = assemble(model, rayleigh_mass=5.0, rayleigh_stiffness=1e-6)
    basis = mean_modes(sysm, model=model, frequency_limit=20e3)
    reduced = project(basis, sysm)
    omegas = shaft_speeds(speed_ratios(model, basis, info["input"]), 15000.0)
    lam, eta, _ = projected_modes(reduced, omegas)
    picks = np.array([3, 10, 17])
    got, shapes, residual = near_modes(reduced, omegas, 1j * basis.angular[picks],
                                       np.eye(basis.n_modes)[:, picks])
    assert residual <= 1e-9
    for sigma in 1j * basis.angular[picks]:
        j = int(np.argmin(np.abs(lam - sigma)))  # the dense mode nearest to the shift
        k = int(np.argmin(np.abs(got - lam[j])))
        assert abs(got[k] / lam[j] - 1) < 1e-9
        assert mac_matrix(eta[:, [j]], shapes[:, [k]])[0, 0] > 1 - 1e-9


def test_truncation_error_estimate_matches_the_projected_eigenvalue_error():
    """Second method: the relative error of the tracked eigenvalues on the first n basis modes
    (against all of them, dense) lies within a factor 2 of :func:`truncation_error`'s
    estimate for every n tried (measured: within 30 %), and the estimate is non-increasing
    in n and zero on the whole basis."""
    from pipeline.modal.campbell import projected_modes, truncate, truncation_error

    model, info = gear_chain(2, 24)
    sysm = assemble(model, rayleigh_mass=5.0, rayleigh_stiffness=1e-6)
    basis = mean_modes(sysm, model=model, frequency_limit=20e3)
    reduced = project(basis, sysm)
    omegas = shaft_speeds(speed_ratios(model, basis, info["input"]), 20000.0)
    chosen = np.array([2, 5, 9])
    estimate = truncation_error(reduced, chosen, [omegas])
    assert np.all(np.diff(estimate, axis=1) <= 1e-18) and np.all(estimate[:, -1] == 0.0)
    lam, _, _ = projected_modes(reduced, omegas)
    for n in (12, 20, 30):
        few, _, _ = projected_modes(truncate(reduced, n), omegas)
        for row, j in enumerate(chosen):
            exact = lam[np.argmin(np.abs(lam - 1j * basis.angular[j]))]
            err = np.min(np.abs(few / exact - 1))
            assert 0.5 * estimate[row, n] <= err <= 2.0 * estimate[row, n], (n, j, err)
