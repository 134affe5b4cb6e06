"""Dynamics of meshes distributed over the face width: several mesh rows (slices) on one
lattice dimension (pipeline.dynamics.harmonic_balance, newmark; pipeline.fem.distributed_mesh).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from pipeline.dynamics import (
    OutputOperator,
    mesh_excitations,
    modal_reduction,
    solve_harmonic_balance,
)
from pipeline.dynamics.newmark import solve_newmark
from pipeline.dynamics.options import SolverOptions
from pipeline.fem import assemble, bearing_load_operators, static
from pipeline.fem.distributed_mesh import distributed_mesh, tilt_axis
from pipeline.fem.examples import two_shaft_helical
from pipeline.fem.mesh_vector import cylindrical_mesh
from pipeline.fem.model import Bearing, Disk, DriveTrain, Mesh, Node, Shaft

AN = np.radians(20.0)
BIG = 1e13     # [N/m, N·m/rad] "rigid" supports (1e4 × k̄, 1e8 × k̄ b²/12)
ZETA = 0.04    # modal damping ratio of every mode


def lines(kbar, load):
    k = kbar * np.array([1.0, 0.2, 0.05 * np.exp(0.7j)])
    s = np.array([load / kbar, 0.8e-6 * np.exp(0.3j), 0.2e-6 * np.exp(1.1j)])
    return k, s


def test_single_slice_reproduces_the_harmonic_balance_of_the_point_element():
    """Kind: regression against today's element (S = 1 ≡ k̄ DᵀD). Two-shaft helical
    model B4 (docs/validation.md §3), Rayleigh damping, two stiffness/STE harmonics: DTE, mesh force
    and bearing load lines of the harmonic balance at 5 speeds agree to 1e-10 relative between the
    single-point mesh and a distributed mesh of one slice (gap terms given)."""
    model, info = two_shaft_helical()
    me = model.meshes[0]
    geo = info["mesh_geometry"][0]
    c1, c2 = (np.asarray(model.nodes[n].position) for n in me.nodes)
    one = dataclasses.replace(model, meshes=(dataclasses.replace(
        me, slices=distributed_mesh(geo, c1, c2, 0.03, 1, crowning=4e-6, misalignment=7e-6)),))
    fe = np.linspace(500.0, 4000.0, 5)
    out = []
    for mod in (model, one):
        system = assemble(mod, rayleigh_mass=100.0, rayleigh_stiffness=1.6e-6)
        k, s = lines(system.mesh_stiffness[0], 5e3)
        meshes = mesh_excitations(system, [k], [s], mean_loads=[5e3])
        bk, bc = bearing_load_operators(mod)
        basis = modal_reduction(system)
        out.append(solve_harmonic_balance(system, meshes, fe, [OutputOperator("b", bk, bc)],
                                          SolverOptions(harmonics=6), basis, stability="none"))
    a, r = out
    for x, y in ((a.dte, r.dte), (a.mesh_force, r.mesh_force),
                 (a.outputs["b"], r.outputs["b"])):
        assert np.abs(x - y).max() <= 1e-10 * np.abs(y).max()


def tilting_pair(count, k=1.0e9, b=0.04, tilt_stiffness=2.0e5, fma=10e-6, inertia=2e-3):
    """Spur pair (r₁ = 40 mm, r₂ = 100 mm, axes +Z): driven gear rigid except its spin, driver
    rigid in translation and in tilt ⟂ t, on ``tilt_stiffness`` k_t about t, diametral
    inertia ``inertia`` I_d; ``count`` slices (0: the single point) with misalignment f_ma."""
    z = (0.0, 0.0, 1.0)
    c1, c2 = np.zeros(3), np.array([0.14, 0.0, 0.0])
    geo = cylindrical_mesh(c1, c2, z, z, 0.04, 0.1, AN)
    sl = distributed_mesh(geo, c1, c2, b, max(count, 1), misalignment=fma)
    t = tilt_axis(sl, geo.direction)
    other = np.cross(z, t)
    k1 = np.zeros((6, 6))
    k1[:3, :3] = BIG * np.eye(3)
    k1[3:, 3:] = BIG * np.outer(other, other) + tilt_stiffness * np.outer(t, t)
    model = DriveTrain(
        nodes=(Node("p", 0.0, tuple(c1)), Node("w", 0.0, tuple(c2))),
        shafts=(Shaft("p", z, tuple(c1), ()), Shaft("w", z, tuple(c2), ())),
        disks=(Disk(0, 1.0, 1e-3, inertia), Disk(1, 5.0, 2e-2, 1e-2)),
        bearings=(Bearing(0, k1, name="b1"), Bearing(1, np.diag([BIG] * 5 + [0.0]), name="b2")),
        meshes=(Mesh((0, 1), geo.vector, k, 0.0, "m", sl if count else None),),
    )
    return model, t


def lumped_tilt_line(k_lines, b, kt, fma, inertia, fe):
    """Hand-built lumped model of the driver tilt θ about t: with uniform slices the torsion
    and the uniform approach carry no moment (Σ w_s ξ_s = 0), so

        I_d θ̈ + 2ζ ω_t I_d θ̇ + (k_t + k(t) b²/12) θ = k(t) f_ma b / 12,

    ω_t² = (k_t + k̄ b²/12)/I_d. Periodic state by shooting over one period (DOP853, rtol
    1e-12): the particular solution y_p and the fundamental matrix Φ give
    y(0) = (I − Φ(T))⁻¹ y_p(T), then y(t) = Φ(t) y(0) + y_p(t), Fourier-analysed on 256
    points. Returns the bearing moment lines k_t Θ_n, n = 0, 1, 2 [N·m]."""
    kbar = k_lines[0].real
    wt = np.sqrt((kt + kbar * b**2 / 12.0) / inertia)
    om = 2.0 * np.pi * fe
    n = np.arange(1, k_lines.size)

    def rhs(t, y):
        kk = kbar + np.real(np.sum(k_lines[1:] * np.exp(1j * n * om * t)))
        a = np.array([[0.0, 1.0], [-(kt + kk * b**2 / 12.0) / inertia, -2.0 * ZETA * wt]])
        z = y.reshape(2, 3)
        out = a @ z
        out[1, 0] += kk * fma * b / (12.0 * inertia)
        return out.ravel()

    period = 1.0 / fe
    y0 = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]).ravel()   # columns: y_p, Φ
    sol = solve_ivp(rhs, (0.0, period), y0, method="DOP853", rtol=1e-12, atol=1e-20,
                    dense_output=True)
    end = sol.y[:, -1].reshape(2, 3)
    start = np.linalg.solve(np.eye(2) - end[:, 1:], end[:, 0])
    ts = np.arange(256) * period / 256
    z = sol.sol(ts).reshape(2, 3, -1)
    theta = z[0, 0] + z[0, 1] * start[0] + z[0, 2] * start[1]
    c = np.fft.rfft(theta) / 256
    # x(t) = Re Σ X_n e^{i n ω t}: X_0 = c_0, X_n = 2 c_n
    return kt * np.array([c[0].real, 2 * c[1], 2 * c[2]])


def test_moment_line_of_a_misaligned_pair_matches_the_lumped_tilt_model():
    """Kind: hand-built lumped model (1-DoF parametric tilt oscillator, integrated in time by
    scipy, independent of the lattice solver). A misaligned spur pair (f_ma = 10 µm over
    b = 40 mm, k̄ = 1e9 N/m with 20 % and 5 % stiffness harmonics, driver tilt on k_t = 2e5
    N·m/rad, I_d = 2e-3 kg·m², ζ = 4 %, fe at 0.3, 0.55 and 1.2 × the tilt frequency):

    * the single-point element gives no moment line about t at the mesh orders (|M| < 1e-9
      of the distributed one: D has no tilt component),
    * the distributed element (S = 4) gives the bearing moment lines k_t Θ_n, n = 0, 1, 2, of
      the lumped model to 1e-6 relative (supports 1e8 × the tilting stiffness),
    * Newmark (the time-domain solver with the rank-4 Woodbury update; modal, 200 steps per
      period, Richardson, transient 20 time constants: 5 leave 4e-4) agrees on order 1 to
      1e-6.
    """
    k, b, kt, fma, inertia, load = 1.0e9, 0.04, 2.0e5, 10e-6, 2e-3, 2e4
    k_lines, s_lines = lines(k, load)
    wt = np.sqrt((kt + k * b**2 / 12.0) / inertia)
    fe = np.array([0.3, 0.55, 1.2]) * wt / (2.0 * np.pi)
    res = {}
    for count in (0, 4):
        model, t = tilting_pair(count, k, b, kt, fma, inertia)
        system = assemble(model)
        meshes = mesh_excitations(system, [k_lines], [s_lines], mean_loads=[load])
        assert len(meshes) == max(count, 1)
        bk, _ = bearing_load_operators(model)
        outputs = [OutputOperator("b", bk)]
        basis = modal_reduction(system, damping_ratio=ZETA)
        resp = solve_harmonic_balance(system, meshes, fe, outputs, SolverOptions(harmonics=8),
                                      basis, stability="none")
        moment = np.einsum("c,scl->sl", t, resp.outputs["b"][:, 3:6])   # driver bearing, about t
        res[count] = (resp, moment, system, meshes, outputs, basis)
        axis = t
    _, m_point = res[0][:2]
    resp, m_dist, system, meshes, outputs, basis = res[4]
    lines_idx = [resp.line(n) for n in (1, 2)]
    assert np.abs(m_point[:, lines_idx]).max() < 1e-9 * np.abs(m_dist[:, lines_idx]).max()
    for i, f in enumerate(fe):
        ref = lumped_tilt_line(k_lines, b, kt, fma, inertia, f)
        got = m_dist[i, [resp.line(0), *lines_idx]]
        np.testing.assert_allclose(got, ref, rtol=1e-6, atol=1e-6 * np.abs(ref).max())
    nm = solve_newmark(system, meshes, fe[:1], outputs,
                       SolverOptions(harmonics=8, steps_per_period=200, richardson=True), basis,
                       stability="none", transient_time_constants=20)
    got = np.einsum("c,scl->sl", axis, nm.outputs["b"][:, 3:6])
    line = nm.line(1)
    assert abs(got[0, line] - m_dist[0, lines_idx[0]]) <= 1e-6 * abs(m_dist[0, lines_idx[0]])


def test_rows_on_one_dimension_are_checked():
    """Kind: input check. Rows naming lattice dimensions must name all of them, 0…L−1."""
    from pipeline.dynamics.model import MeshExcitation, row_dimensions

    v = np.ones(12)
    a = MeshExcitation(v, [1e9], [0.0], dimension=0)
    b = MeshExcitation(v, [1e9], [0.0], dimension=2)
    c = MeshExcitation(v, [1e9], [0.0])
    with pytest.raises(ValueError, match="0, 1"):
        row_dimensions([a, b])
    with pytest.raises(ValueError, match="every mesh row or for none"):
        row_dimensions([a, c])
    np.testing.assert_array_equal(row_dimensions([a, a]), [0, 0])


def test_static_slice_loads_agree_with_the_harmonic_balance_mean():
    """Kind: second solver (the static solve with the slice separations against the 0 Hz
    line of the harmonic balance with the static offset). Misaligned pair, S = 4: the mean
    driver-bearing moment of the balance equals the static one to 1e-9 relative."""
    k, b, kt, fma, load = 1.0e9, 0.04, 2.0e5, 10e-6, 2e4
    model, t = tilting_pair(4, k, b, kt, fma)
    system = assemble(model)
    k_lines = np.array([k, 0.0])
    s_lines = np.array([load / k, 0.0])
    meshes = mesh_excitations(system, [k_lines], [s_lines], mean_loads=[load])
    basis_k = static.rigid_modes(system.stiffness, model=model)
    f, _ = static.balanced_torque_load(model, basis_k, 0, load * 0.04 * np.cos(AN), 1)
    q = static.solve_static(system.stiffness, f + static.gap_load(model), basis=basis_k)
    ref = static.bearing_loads(model, q)[0, 3:6] @ t
    bk, _ = bearing_load_operators(model)
    resp = solve_harmonic_balance(system, meshes, [100.0], [OutputOperator("b", bk)],
                                  SolverOptions(harmonics=2),
                                  modal_reduction(system, damping_ratio=ZETA), static_load=f,
                                  stability="none")
    got = (resp.outputs["b"][0, 3:6, resp.line(0)] @ t).real
    assert got == pytest.approx(ref, rel=1e-9)
    assert abs(ref) > 1.0   # the misalignment loads the tilt: k f_ma b/12 k_t/(k_t + k b²/12)
