"""Alternative solver paths agree: gyroscopic modal (projected Ω G, dense per-harmonic solves)
against direct sparse solves of Z(ω) = K̄ − ω²M + iωC(Ω); full-space Newmark (sparse LU once,
Woodbury update for two meshes) against the harmonic balance; input checks."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pipeline.dynamics import (
    MeshExcitation,
    OutputOperator,
    bearing_output,
    displacement_output,
    mesh_excitations,
    mesh_frequencies,
    modal_reduction,
    solve_harmonic_balance,
)
from pipeline.dynamics.newmark import solve_newmark
from pipeline.dynamics.options import SolverOptions
from pipeline.fem import assemble, bearing_load_operators
from pipeline.fem.examples import two_shaft_helical

from .test_two_meshes import RATIO, toy


def test_gyroscopic_modal_against_direct():
    """Reference: direct sparse solves with the physical C(Ω) = C + Σ Ω_s G_s (exact up to
    round-off). B4 model at a pinion speed of 2000 rad/s (wheel −750 rad/s), Rayleigh damping:
    the modal path with all modes, the projected damping and gyroscopic matrices
    (docs/solvers.md §3) agrees on DTE, bearing-load and displacement lines within 1e-6 of the
    largest line; gyroscopics change the bearing lines by > 1e-4 (so the check is not void); the
    bearing output built with bearing_output equals the fem operator rows."""
    model, _ = two_shaft_helical()
    system = assemble(model, rayleigh_mass=100.0, rayleigh_stiffness=1.6e-6)
    kbar = system.mesh_stiffness[0]
    meshes = mesh_excitations(system, [kbar * np.array([1.0, 0.1])], [[3e-6, 1e-6]])
    bk, bc = bearing_load_operators(model)
    b0 = model.bearings[0]
    dofs = 6 * b0.node + np.arange(6)
    outs = [OutputOperator("bearing", bk, bc),
            bearing_output("b0", dofs, b0.stiffness, model.n_dof, b0.damping),
            displacement_output("gear", 6 * model.node_index("pinion", 0.2) + np.arange(6),
                                model.n_dof)]
    speeds = {"pinion": np.array([2000.0]), "wheel": np.array([-750.0])}
    fe = np.array([2000.0 * 30 / (2 * np.pi)])
    basis = modal_reduction(system)
    assert basis.damping_matrix is None
    rm = solve_harmonic_balance(system, meshes, fe, outs, SolverOptions(harmonics=3), basis,
                                shaft_speeds=speeds, stability="none")
    rd = solve_harmonic_balance(system, meshes, fe, outs,
                                SolverOptions(harmonics=3, reduction="direct"),
                                shaft_speeds=speeds, stability="none")
    r0 = solve_harmonic_balance(system, meshes, fe, outs,
                                SolverOptions(harmonics=3, reduction="direct"), stability="none")
    for name in ("bearing", "gear"):
        scale = np.abs(rd.outputs[name]).max()
        np.testing.assert_allclose(rm.outputs[name], rd.outputs[name], rtol=0,
                                   atol=1e-6 * scale)
    np.testing.assert_allclose(rm.dte, rd.dte, rtol=0, atol=1e-6 * np.abs(rd.dte).max())
    change = np.abs(rd.outputs["bearing"] - r0.outputs["bearing"]).max()
    assert change > 1e-4 * np.abs(r0.outputs["bearing"]).max()
    np.testing.assert_allclose(rd.outputs["b0"], rd.outputs["bearing"][:, :6], rtol=1e-12,
                               atol=1e-12 * np.abs(rd.outputs["b0"]).max())


def test_full_space_newmark_two_meshes():
    """Reference: harmonic balance (modal, N = 6) on the 3-inertia two-mesh toy. Newmark on the
    full system (sparse LU of K̄ + M/(βΔt²) + γC/(βΔt) once, Woodbury rank-2 update per step,
    rigid drift projected out; 100/200 steps per fe1 period, Richardson): the 8 largest DTE
    lines and the mesh-force lines within 0.5 % of the largest line, the nodal rotations
    (M-orthogonal to the kinematic mode in both solvers) within 0.5 %."""
    system, meshes, fn = toy()
    fe1 = 0.5 * fn[0]
    fe = np.array([[fe1, RATIO * fe1]])
    out = [displacement_output("theta", [0, 1, 2], 3)]
    hb = solve_harmonic_balance(system, meshes, fe, out, SolverOptions(harmonics=6))
    nm = solve_newmark(system, meshes, fe, out,
                       SolverOptions(harmonics=6, reduction="direct", steps_per_period=100,
                                     richardson=True))
    for m in range(2):
        big = np.abs(hb.dte[0, m]).max()
        top = np.argsort(-np.abs(hb.dte[0, m]))[:8]
        assert np.abs(nm.dte[0, m, top] - hb.dte[0, m, top]).max() < 5e-3 * big
        bigf = np.abs(hb.mesh_force[0, m]).max()
        assert np.abs(nm.mesh_force[0, m, top] - hb.mesh_force[0, m, top]).max() < 5e-3 * bigf
    th_hb, th_nm = hb.outputs["theta"][0], nm.outputs["theta"][0]
    assert np.abs(th_nm - th_hb).max() < 5e-3 * np.abs(th_hb).max()


def test_input_checks():
    """Reference: config/README.md (bad input fails before any computation) — with the reason (mean
    stiffness mismatch, wrong vector, ratios changing with speed, unknown method, missing mesh
    frequency per rpm); mesh_frequencies scales fe_m = (fe_m/n) n exactly."""
    system, meshes, _ = toy()
    with pytest.raises(ValueError, match="K_0"):
        bad = [MeshExcitation(meshes[0].vector, [2e8, 1e7], [1e-6]), meshes[1]]
        solve_harmonic_balance(system, bad, [100.0, 40.0])
    with pytest.raises(ValueError, match="vector"):
        bad = [MeshExcitation(np.ones(3), meshes[0].stiffness_lines, [1e-6]), meshes[1]]
        solve_harmonic_balance(system, bad, [100.0, 40.0])
    with pytest.raises(ValueError, match="ratios"):
        solve_harmonic_balance(system, meshes, [[100.0, 40.0], [200.0, 90.0]])
    with pytest.raises(ValueError, match="reduction"):
        solve_harmonic_balance(system, meshes, [100.0, 40.0],
                               options=SolverOptions(reduction="fast"))
    with pytest.raises(ValueError, match="frequency_per_rpm"):
        mesh_frequencies(meshes, [1000.0])
    tagged = [dataclasses.replace(me, frequency_per_rpm=f) for me, f in zip(
        meshes, (25 / 60, 10 / 60), strict=True)]
    np.testing.assert_allclose(mesh_frequencies(tagged, [600.0, 1200.0]),
                               [[250.0, 100.0], [500.0, 200.0]], rtol=1e-15)


def test_gyroscopic_newmark_against_direct():
    """Reference: harmonic balance with direct sparse solves of Z(ω) with C(Ω). B4 model,
    z₁ = 30, fe = 340 Hz (next to the 341–349 Hz tilt/bending group) at the consistent shaft
    speeds (pinion 2π fe/30 rad/s, wheel −(45/120) of it): gyroscopics change the bearing lines
    by ≈ 29 %. Newmark in modal space with the projected Ω G_s (dense modal damping, all modes,
    60/120 steps per period + Richardson, transient 12/(ζω): the third-harmonic bearing
    lines are 10²–10³× below the first, so the 184 Hz start-up transient must decay far): bearing
    lines 1–3 within 1 %
    (norm over the 6 components of each bearing) and DTE lines 1–3 within 1 %."""
    model, _ = two_shaft_helical()
    system = assemble(model, rayleigh_mass=100.0, rayleigh_stiffness=1.6e-6)
    kbar = system.mesh_stiffness[0]
    meshes = mesh_excitations(system, [kbar * np.array([1.0, 0.1, 0.03])],
                              [[3e-6, 1e-6, 0.3e-6]])
    bk, bc = bearing_load_operators(model)
    outs = [OutputOperator("bearing", bk, bc)]
    fe = np.array([340.0])
    om = 2 * np.pi * fe / 30
    speeds = {"pinion": om, "wheel": -om * 45 / 120}
    rd = solve_harmonic_balance(system, meshes, fe, outs,
                                SolverOptions(harmonics=4, reduction="direct"),
                                shaft_speeds=speeds)
    r0 = solve_harmonic_balance(system, meshes, fe, outs,
                                SolverOptions(harmonics=4, reduction="direct"))
    nm = solve_newmark(system, meshes, fe, outs,
                       SolverOptions(harmonics=4, steps_per_period=60, richardson=True),
                       shaft_speeds=speeds, transient_time_constants=12)

    def rel(a, b):
        a = a[0, :, 1:4].reshape(-1, 6, 3)
        b = b[0, :, 1:4].reshape(-1, 6, 3)
        return np.linalg.norm(a - b, axis=1) / np.linalg.norm(b, axis=1)

    assert rel(r0.outputs["bearing"], rd.outputs["bearing"]).max() > 0.2
    assert rel(nm.outputs["bearing"], rd.outputs["bearing"]).max() < 0.01
    assert np.abs(nm.dte[0, 0, 1:4] / rd.dte[0, 0, 1:4] - 1).max() < 0.01


def test_bearing_between_nodes_output():
    """Reference: pipeline.fem.bearing_load_operators (eq. 11 rows of the model's own bearing
    table). A soft 6×6 coupling between the pinion-shaft end (station 0.4 m) and the wheel-shaft
    start is added to B4; bearing_output with the caller-supplied 6×12 link transform gives the
    same harmonic-balance lines as the fem operator rows to 1e-12 relative, damping part
    included."""
    import dataclasses as dc

    from pipeline.fem import Bearing
    from pipeline.fem.bearing import link_transform

    model, _ = two_shaft_helical()
    na, nb = model.node_index("pinion", 0.4), model.node_index("wheel", 0.0)
    kl = np.diag([1e6, 1e6, 1e6, 1e3, 1e3, 0.0])
    cl = 1e-4 * kl
    model = dc.replace(model, bearings=model.bearings + (Bearing(na, kl, cl, other=nb,
                                                                 name="link"),))
    system = assemble(model, rayleigh_mass=100.0, rayleigh_stiffness=1.6e-6)
    kbar = system.mesh_stiffness[0]
    meshes = mesh_excitations(system, [kbar * np.array([1.0, 0.1])], [[3e-6, 1e-6]])
    bk, bc = bearing_load_operators(model)
    i = len(model.bearings) - 1
    fem_rows = OutputOperator("fem", bk[6 * i:6 * i + 6], bc[6 * i:6 * i + 6])
    t = link_transform(model.nodes[na].position, model.nodes[nb].position)
    dofs = np.concatenate([6 * na + np.arange(6), 6 * nb + np.arange(6)])
    mine = bearing_output("link", dofs, kl, model.n_dof, cl, transform=t)
    r = solve_harmonic_balance(system, meshes, [1500.0, 4000.0], [fem_rows, mine],
                               SolverOptions(harmonics=3))
    ref = r.outputs["fem"]
    assert np.abs(ref[..., 1]).max() > 0
    np.testing.assert_allclose(r.outputs["link"], ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_complex_mode_transfer_equals_dense_solves():
    """Reference: batched dense solves of (Λ − ω²I + iωC_m(Ω)) Q = b. The complex-mode path
    (used beyond 40 distinct frequencies) on the projected B4 modal system at 2000 rad/s
    (modes ≤ 40 kHz, 61 frequencies incl. negative ones) agrees within 1e-8 relative."""
    from pipeline.dynamics.receptances import _modal_dense_transfer, modal_damping

    model, _ = two_shaft_helical()
    system = assemble(model, rayleigh_mass=100.0, rayleigh_stiffness=1.6e-6)
    basis = modal_reduction(system, max_frequency=40e3)
    cm = modal_damping(basis, {"pinion": 2000.0, "wheel": -750.0})
    lam, b = basis.omega**2, basis.mesh_modal
    omega = 2 * np.pi * np.linspace(-9e3, 21e3, 61)
    q_modes = _modal_dense_transfer(lam, cm, b, omega)
    q_dense = np.stack([np.linalg.solve(np.diag(lam - w**2) + 1j * w * cm, b) for w in omega])
    np.testing.assert_allclose(q_modes, q_dense, rtol=0, atol=1e-8 * np.abs(q_dense).max())
    few = _modal_dense_transfer(lam, cm, b, omega[:20])
    np.testing.assert_allclose(few, q_dense[:20], rtol=0, atol=1e-12 * np.abs(q_dense).max())


def test_sparse_modal_reduction_reaches_the_frequency_limit():
    """Second solver (dense eigh): the sparse shift-invert path keeps every mode below
    ``max_frequency`` even when there are more than its first batch of 200 (a grounded
    spring–mass chain of 400 DoF, 300 modes below the limit): same frequencies to 1e-9."""
    import scipy.sparse as sps

    from pipeline.dynamics.model import linear_system, modal_reduction

    n = 400
    main = np.full(n, 2.0e6)
    off = np.full(n - 1, -1.0e6)
    k = sps.diags([off, main, off], [-1, 0, 1], format="csr")
    m = sps.identity(n, format="csr")
    d = np.zeros((1, n))
    d[0, 0] = 1.0
    system = linear_system(m, k, mesh_vectors=d, mesh_stiffness=np.array([0.0]))
    dense = modal_reduction(system, residual=False)
    limit = 0.5 * (dense.frequencies[299] + dense.frequencies[300])
    sparse = modal_reduction(system, max_frequency=limit, residual=False, dense_limit=10)
    assert sparse.frequencies.size == 300
    np.testing.assert_allclose(sparse.frequencies, dense.frequencies[:300], rtol=1e-9)


def test_lattice_point_modes_equal_per_speed_complex_modes(monkeypatch):
    """Second method: the lattice-point complex modes of a long block (one companion
    eigendecomposition per half-lattice point, :class:`~pipeline.dynamics.receptances.
    LatticeModes`) against the per-speed path (complex modes of the state matrix, or dense
    solves) on the B4 model with Rayleigh damping and gyroscopic terms at 6 speeds (pinion
    300…2000 rad/s, wheel −(30/80) of it, modes ≤ 40 kHz): DTE, mesh-force and bearing-load
    lines agree within 1e-9 of the largest line; the lattice path ran (its modes are kept on the
    basis) and gyroscopics change the bearing lines by > 1e-4 (the check is not void); a later
    call at 1.5× the speeds reuses the kept modes, checks them at its speeds and agrees too."""
    import pipeline.dynamics.receptances as rec

    model, _ = two_shaft_helical()
    system = assemble(model, rayleigh_mass=100.0, rayleigh_stiffness=1.6e-6)
    kbar = system.mesh_stiffness[0]
    meshes = mesh_excitations(system, [kbar * np.array([1.0, 0.1, 0.03])], [[3e-6, 1e-6, 4e-7]])
    outs = [OutputOperator("bearing", *bearing_load_operators(model))]
    pinion = np.linspace(300.0, 2000.0, 6)
    speeds = {"pinion": pinion, "wheel": -0.375 * pinion}
    fe = pinion * 30 / (2 * np.pi)
    opts = SolverOptions(harmonics=4)

    def solve(threshold, spin=speeds):
        monkeypatch.setattr(rec, "LATTICE_MODES_MIN_SPEEDS", threshold)
        basis = modal_reduction(system, max_frequency=40e3)
        r = solve_harmonic_balance(system, meshes, fe, outs, opts, basis, shaft_speeds=spin,
                                   stability="none")
        return r, basis

    per_speed, b1 = solve(np.inf)
    block, b2 = solve(0.0)
    still, _ = solve(np.inf, None)
    assert "_lattice_modes" not in b1.__dict__ and "_lattice_modes" in b2.__dict__
    for ref, new in ((per_speed.dte, block.dte), (per_speed.mesh_force, block.mesh_force),
                     (per_speed.outputs["bearing"], block.outputs["bearing"])):
        np.testing.assert_allclose(new, ref, rtol=0, atol=1e-9 * np.abs(ref).max())
    change = np.abs(per_speed.outputs["bearing"] - still.outputs["bearing"]).max()
    assert change > 1e-4 * np.abs(still.outputs["bearing"]).max()
    # a later chunk at higher speeds reuses the kept modes, checked at its own speeds
    faster = {k: 1.5 * v for k, v in speeds.items()}
    monkeypatch.setattr(rec, "LATTICE_MODES_MIN_SPEEDS", np.inf)
    reused = solve_harmonic_balance(system, meshes, 1.5 * fe, outs, opts, b2,
                                    shaft_speeds=faster, stability="none")
    ref = solve_harmonic_balance(system, meshes, 1.5 * fe, outs, opts,
                                 modal_reduction(system, max_frequency=40e3),
                                 shaft_speeds=faster, stability="none")
    assert max(b2.__dict__["_lattice_modes"].checked) == pytest.approx(1.5 * max(
        b2.__dict__["_lattice_modes"].checked[:2]), rel=1e-12)
    np.testing.assert_allclose(reused.outputs["bearing"], ref.outputs["bearing"], rtol=0,
                               atol=1e-9 * np.abs(ref.outputs["bearing"]).max())


def test_output_rows_rebuild_every_row():
    """Invariant: every row of the stacked output operators [A; B] is scale × one of the
    distinct row directions the lattice-point path multiplies (bitwise on the B4 bearing
    operators, listed twice as the response stage does: total and elastic loads), with fewer
    distinct rows than rows."""
    from pipeline.dynamics.model import output_stack
    from pipeline.dynamics.receptances import _output_rows

    model, _ = two_shaft_helical()
    system = assemble(model, rayleigh_mass=100.0, rayleigh_stiffness=1.6e-6)
    bk, bc = bearing_load_operators(model)
    a, bv = output_stack([OutputOperator("b", bk, bc), OutputOperator("e", bk, None)],
                         model.n_dof)
    basis = modal_reduction(system, max_frequency=20e3)
    rows, index, scale = _output_rows(basis, a, bv)
    stacked = np.vstack([a.toarray(), bv.toarray()]) @ basis.shapes
    rebuilt = np.where(index[:, None] >= 0, rows[np.maximum(index, 0)], 0.0) * scale[:, None]
    np.testing.assert_allclose(rebuilt, stacked, rtol=1e-15,
                               atol=1e-15 * np.abs(stacked).max())
    assert rows.shape[0] < stacked.shape[0] / 2
