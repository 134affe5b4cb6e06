"""Multi-DoF geared model (pipeline.fem.examples.two_shaft_helical, model B4 of
docs/validation.md §3 as a template):
harmonic balance (modal + residual, direct) against the Newmark reference, quasi-static limit,
resonance estimate, residual correction and the convergence check."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.dynamics import (
    OutputOperator,
    displacement_output,
    mesh_excitations,
    modal_reduction,
    solve_harmonic_balance,
)
from pipeline.dynamics.convergence import check_convergence
from pipeline.dynamics.newmark import solve_newmark
from pipeline.dynamics.options import SolverOptions
from pipeline.fem import (
    assemble,
    balanced_torque_load,
    bearing_load_operators,
    bearing_loads,
    rigid_modes,
    solve_static,
)
from pipeline.fem.examples import two_shaft_helical

W = 5e3  # mean transmitted load [N] (model B4, docs/validation.md §3)


@pytest.fixture(scope="module")
def geared():
    """B4 model, Rayleigh damping α = 100 1/s, β = 1.6e-6 s (ζ ≈ 4 % at 184 Hz, 3.7 % at the
    7.27 kHz high-ρ mode); the stiffness and STE lines of model B4 (docs/validation.md §3)."""
    model, info = two_shaft_helical()
    system = assemble(model, rayleigh_mass=100.0, rayleigh_stiffness=1.6e-6)
    kbar = system.mesh_stiffness[0]
    k_lines = kbar * np.array([1.0, 0.15, 0.05 * np.exp(0.5j), 0.02 * np.exp(1j)])
    s_lines = np.array([W / kbar, 1e-6 * np.exp(0.3j), 0.4e-6 * np.exp(0.8j),
                        0.15e-6 * np.exp(1.3j)])
    meshes = mesh_excitations(system, [k_lines], [s_lines])
    bk, bc = bearing_load_operators(model)
    gear = model.node_index("pinion", 0.2)
    outputs = [OutputOperator("bearing", bk, bc),
               displacement_output("pinion_gear", 6 * gear + np.arange(6), model.n_dof)]
    full = modal_reduction(system)
    return dict(model=model, info=info, system=system, meshes=meshes, outputs=outputs,
                basis=full)


def _high_rho_mode(basis):
    j = int(np.argmax(basis.energy_ratio[:, 0]))
    return j, basis.frequencies[j], basis.energy_ratio[j, 0]


def _bearing_error(a, b):
    """Per bearing and line: ‖F_a − F_b‖ / ‖F_b‖ over the 6 components (n_s, n_bearing, L)."""
    a = a.reshape(a.shape[0], -1, 6, a.shape[-1])
    b = b.reshape(b.shape[0], -1, 6, b.shape[-1])
    return np.linalg.norm(a - b, axis=2) / np.linalg.norm(b, axis=2)


def test_harmonic_balance_against_newmark(geared):
    """Reference: Newmark average acceleration (modal, all 299 modes, 100/200 steps per mesh
    period Richardson-extrapolated, transient 5/(ζω) of the lowest mesh-excited mode) at
    fe = 3 kHz and at 0.98 × the highest-ρ mode (7.27 kHz, ρ = 0.34). Harmonic balance,
    modal basis ≤ 2 × 3 × fe_max + static residual, and direct sparse solves: DTE lines 1–3
    within 1 % relative, bearing-load lines 1–3 within 1 % (vector norm over the 6
    components of each bearing); modal + residual and direct: DTE within 3e-3 of each other
    (measured 1.6e-3), bearing lines within 1e-2 (measured 5e-3)."""
    g = geared
    _, f_hi, rho = _high_rho_mode(g["basis"])
    assert rho > 0.3
    fe = np.array([3000.0, 0.98 * f_hi])
    trunc = modal_reduction(g["system"], max_frequency=2 * 3 * fe.max())
    assert trunc.n_modes < g["basis"].n_modes
    hb = solve_harmonic_balance(g["system"], g["meshes"], fe, g["outputs"],
                                SolverOptions(harmonics=6), trunc)
    hd = solve_harmonic_balance(g["system"], g["meshes"], fe, g["outputs"],
                                SolverOptions(harmonics=6, reduction="direct"))
    nm = solve_newmark(g["system"], g["meshes"], fe, g["outputs"],
                       SolverOptions(harmonics=6, steps_per_period=100, richardson=True),
                       g["basis"])
    assert hb.stable.all() and hd.stable.all()
    lines = [1, 2, 3]
    for h in (hb, hd):
        np.testing.assert_array_equal(h.mesh_orders[:4, 0], nm.mesh_orders[:4, 0])
        err = np.abs(h.dte[:, 0, lines] / nm.dte[:, 0, lines] - 1)
        assert err.max() < 0.01, err
        eb = _bearing_error(h.outputs["bearing"][..., lines], nm.outputs["bearing"][..., lines])
        assert eb.max() < 0.01, eb
    # modal + residual and direct agree far tighter than the 1 % Newmark budget
    np.testing.assert_allclose(hb.dte[..., :4], hd.dte[..., :4], rtol=3e-3)
    np.testing.assert_allclose(hb.dte, hd.dte, rtol=0, atol=1e-3 * np.abs(hd.dte).max())
    # bearing loads: 5e-3 measured; the static residual ignores the damping of the truncated
    # modes, which stiffness-proportional (β) damping makes large (ζ ≈ 0.2 at 43 kHz)
    eb = _bearing_error(hb.outputs["bearing"][..., 1:4], hd.outputs["bearing"][..., 1:4])
    assert eb.max() < 1e-2
    np.testing.assert_allclose(hb.outputs["pinion_gear"], hd.outputs["pinion_gear"],
                               rtol=3e-3, atol=1e-3 * np.abs(hd.outputs["pinion_gear"]).max())


def test_quasi_static_limit(geared):
    """Reference: docs/equations.md §2 invariant. Synthetic excitation δ_s = W/k(t) (lines by FFT),
    fe = 0.01 Hz (fe/f₁ ≈ 5e-5): D q reproduces δ_s to 1e-6 relative; with the applied torque
    load (static_load) the mean bearing loads equal pipeline.fem's static bearing loads to
    1e-6 relative (and their fluctuation is < 1e-6 of them); the mean mesh force equals the
    static mesh force W = k̄ D K̄⁺ F to 1e-6, and its fluctuation vanishes to 1e-6 W."""
    g = geared
    model, system = g["model"], g["system"]
    basis = g["basis"]
    nb = rigid_modes(system.stiffness, model=model)
    f, _ = balanced_torque_load(model, nb, g["info"]["input"], 200.0, g["info"]["output"])
    q_static = solve_static(system.stiffness, f, basis=nb)
    w_static = float(system.mesh_stiffness[0] * (system.mesh_vectors @ q_static)[0])
    kbar = system.mesh_stiffness[0]
    theta = 2 * np.pi * np.arange(256) / 256
    k_t = kbar * (1 + 0.15 * np.cos(theta) + 0.05 * np.cos(2 * theta + 0.5))
    c = np.fft.rfft(w_static / k_t) / 256
    s_lines = np.concatenate([[c[0].real], 2 * c[1:9]])
    k_lines = kbar * np.array([1.0, 0.15, 0.05 * np.exp(0.5j)])
    meshes = mesh_excitations(system, [k_lines], [s_lines], mean_loads=[w_static])
    n = 10
    r = solve_harmonic_balance(system, meshes, 0.01, g["outputs"][:1],
                               SolverOptions(harmonics=n), basis, static_load=f)
    dte = r.dte[0, 0, :9]
    assert np.linalg.norm(dte - s_lines) < 1e-6 * np.linalg.norm(s_lines)
    fb = bearing_loads(model, q_static).reshape(-1)
    mean = r.outputs["bearing"][0, :, 0]
    np.testing.assert_allclose(mean.real, fb, rtol=0, atol=1e-6 * np.abs(fb).max())
    assert np.abs(r.outputs["bearing"][0, :, 1:]).max() < 1e-6 * np.abs(fb).max()
    assert abs(r.mesh_force[0, 0, 0] - w_static) < 1e-6 * w_static
    assert np.abs(r.mesh_force[0, 0, 1:]).max() < 1e-6 * w_static
    # the static balance itself: the mean bearing forces balance the mesh and torque loads
    assert abs(np.sum(mean.reshape(-1, 6)[:, :3], axis=0)).max() < 1e-6 * np.abs(fb).max()


def test_resonance_estimate(geared):
    """Reference: docs/modes.md §2 estimate DTE/STE ≈ ρ_j/(2ζ_j) at h·fe = f_j
    (order-of-magnitude check). Pure STE excitation (no stiffness fluctuation), modal damping
    2 % on all modes: |DTE₁|/|STE₁| at fe = f_j of the highest-ρ mode within ±35 % of
    ρ_j/(2ζ_j) (the rest of the modes add a background of order 1 − ρ_j)."""
    g = geared
    basis = modal_reduction(g["system"], damping_ratio=0.02)
    j, f_j, rho = _high_rho_mode(basis)
    kbar = g["system"].mesh_stiffness[0]
    meshes = mesh_excitations(g["system"], [[kbar]], [[W / kbar, 1e-6]])
    r = solve_harmonic_balance(g["system"], meshes, f_j, options=SolverOptions(harmonics=2),
                               basis=basis)
    ratio = abs(r.dte[0, 0, 1]) / 1e-6
    estimate = rho / (2 * 0.02)
    assert 0.65 * estimate < ratio < 1.35 * estimate, (ratio, estimate)
    # and far from resonance the DTE/STE ratio is of order 1 (quasi-static: exactly 1)
    r0 = solve_harmonic_balance(g["system"], meshes, 1.0, options=SolverOptions(harmonics=2),
                                basis=basis)
    assert abs(abs(r0.dte[0, 0, 1]) / 1e-6 - 1) < 1e-4


def test_static_residual_correction(geared):
    """Reference: direct sparse solves (exact up to round-off). Modes ≤ 30 kHz (81 modes) at
    fe = 3 kHz (docs/solvers.md §3): with the residual correction the DTE lines 0–3 are within 5e-4
    relative of the direct solve (measured 2e-4) and at least 10× closer than without it
    (measured 3e-3)."""
    g = geared
    fe = 3000.0
    with_res = modal_reduction(g["system"], max_frequency=30e3)
    without = modal_reduction(g["system"], max_frequency=30e3, residual=False)
    ref = solve_harmonic_balance(g["system"], g["meshes"], fe,
                                 options=SolverOptions(harmonics=6, reduction="direct"))
    e = []
    for b in (with_res, without):
        r = solve_harmonic_balance(g["system"], g["meshes"], fe,
                                   options=SolverOptions(harmonics=6), basis=b)
        e.append(np.abs(r.dte[0, 0, :4] / ref.dte[0, 0, :4] - 1).max())
    assert e[0] < 5e-4 and e[0] * 10 < e[1], e


def test_convergence_check(geared):
    """Reference: the solver against itself with N → 2N and against the direct method
    (docs/solvers.md §2.3: N = 6 matches N = 14 to 6–7 digits). With N = 6 the check passes at
    1e-4; with N = 1 (harmonic 2 and 3 of the excitation truncated) it fails."""
    g = geared
    ok = check_convergence(g["system"], g["meshes"], 3000.0, g["outputs"][:1],
                           SolverOptions(harmonics=6), g["basis"], tolerance=1e-4)
    assert ok.converged, ok
    bad = check_convergence(g["system"], g["meshes"], 3000.0, g["outputs"][:1],
                            SolverOptions(harmonics=1), g["basis"], reference_basis=None,
                            tolerance=1e-4)
    assert not bad.converged and bad.harmonics["dte"] > 1e-3


def test_parametric_instability_of_the_geared_model(geared):
    """Reference: first-order threshold ε ρ_j > 4ζ_j (docs/solvers.md §6.1). Highest-ρ
    mode f_j = 7.27 kHz, ρ_j = 0.34, ζ = 2 % (threshold ε = 0.235): with ε₁ = 0.4 the speeds
    fe = (0.995, 1, 1.005) × 2 f_j are flagged by the screen and confirmed unstable by the
    modal Floquet multipliers, fe = 0.8 × 2 f_j is not; with ε₁ = 0.15 (below threshold) no
    speed is unstable; the harmonic balance marks exactly the unstable speeds."""
    g = geared
    basis = modal_reduction(g["system"], damping_ratio=0.02)
    _, f_j, rho = _high_rho_mode(basis)
    assert 4 * 0.02 / rho < 0.4
    kbar = g["system"].mesh_stiffness[0]
    fe = np.array([0.8, 0.995, 1.0, 1.005]) * 2 * f_j
    for eps, expect in ((0.4, [False, True, True, True]), (0.15, [False] * 4)):
        meshes = mesh_excitations(g["system"], [kbar * np.array([1.0, eps])], [[3e-6, 1e-6]])
        r = solve_harmonic_balance(g["system"], meshes, fe, options=SolverOptions(harmonics=4),
                                   basis=basis)
        np.testing.assert_array_equal(~r.stable, expect)
        assert all(("Floquet" in s) == e for s, e in zip(r.stability_reason, expect,
                                                         strict=True))
        assert np.isnan(r.dte[~r.stable]).all() and np.isfinite(r.dte[r.stable]).all()
