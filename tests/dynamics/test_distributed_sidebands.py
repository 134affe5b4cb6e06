"""Meshes distributed over the face width with shaft-order (sideband) excitation: slice rows
on a mesh dimension that owns a shaft dimension (pipeline.dynamics.model.distribute,
reduced_problem.reduced_problem with ``dimensions`` and ``shaft_harmonics``, newmark).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp

from pipeline.dynamics import OutputOperator, modal_reduction, solve_harmonic_balance
from pipeline.dynamics.model import MeshExcitation, clocked, distribute
from pipeline.dynamics.newmark import solve_newmark
from pipeline.dynamics.options import SolverOptions
from pipeline.dynamics.reduced_problem import reduced_problem
from pipeline.fem import assemble, bearing_load_operators
from pipeline.fem.distributed_mesh import distributed_mesh
from pipeline.fem.examples import two_shaft_helical

from .test_distributed_dynamics import ZETA, tilting_pair

Z = 6          # pinion teeth: the lines span one pinion revolution, Z mesh periods


def revolution_lines(kbar, load):
    """Stiffness and STE over one pinion revolution (index = pinion shaft order, mesh order
    i/Z): mesh order 1 and 2 with sidebands at 1 ± 1/Z, a once-per-revolution runout line."""
    k = np.zeros(2 * Z + 2, complex)
    s = np.zeros(2 * Z + 2, complex)
    k[0], k[Z], k[2 * Z] = kbar, 0.2 * kbar, 0.05 * kbar * np.exp(0.7j)
    k[Z - 1], k[Z + 1] = 0.03 * kbar * np.exp(0.4j), 0.02 * kbar * np.exp(-0.9j)
    s[0], s[Z], s[2 * Z] = load / kbar, 0.8e-6 * np.exp(0.3j), 0.2e-6 * np.exp(1.1j)
    s[1], s[Z - 1], s[Z + 1] = 1.0e-6 * np.exp(0.5j), 0.1e-6, 0.15e-6j
    return k, s


def per_mesh(system, k, s, load, angle=0.0):
    """One revolution-line excitation of the only mesh (vector of its first row), clocked."""
    vec = sp.csr_matrix(system.mesh_vectors)[0].toarray().ravel()
    me = MeshExcitation(vec, k, s, load, "m", mesh_periods=Z, shaft="p")
    return clocked(me, angle, Z) if angle else me


def test_single_slice_with_sidebands_reproduces_the_point_element():
    """Kind: regression against the point element with sidebands (itself checked against
    Newmark in test_sidebands). Two-shaft helical model B4 (docs/validation.md §3), revolution lines
    over Z = 6 mesh periods, N = 4, J = 2, pinion clocked by 0.3 rad: DTE, mesh force and bearing
    load lines agree to 1e-10 relative between the single-point mesh and one slice."""
    model, info = two_shaft_helical()
    me = model.meshes[0]
    geo = info["mesh_geometry"][0]
    c1, c2 = (np.asarray(model.nodes[n].position) for n in me.nodes)
    one = dataclasses.replace(model, meshes=(dataclasses.replace(
        me, slices=distributed_mesh(geo, c1, c2, 0.03, 1, crowning=4e-6, misalignment=7e-6)),))
    fe = np.linspace(500.0, 4000.0, 4)
    out = []
    for mod in (model, one):
        system = assemble(mod, rayleigh_mass=100.0, rayleigh_stiffness=1.6e-6)
        k, s = revolution_lines(system.mesh_stiffness[0], 5e3)
        meshes = distribute(system, [per_mesh(system, k, s, 5e3, 0.3)])
        bk, bc = bearing_load_operators(mod)
        out.append(solve_harmonic_balance(system, meshes, fe, [OutputOperator("b", bk, bc)],
                                          SolverOptions(harmonics=4, shaft_harmonics=2),
                                          modal_reduction(system), stability="none"))
    a, r = out
    assert a.shafts == r.shafts == ("p",)
    for x, y in ((a.dte, r.dte), (a.mesh_force, r.mesh_force),
                 (a.outputs["b"], r.outputs["b"])):
        assert np.abs(x - y).max() <= 1e-10 * np.abs(y).max()


def test_slices_on_a_shaft_dimension_against_newmark():
    """Kind: second solver (Newmark average acceleration, modal, 200 steps per mesh period,
    Richardson, 20 time constants of transient: an independent time integration of the same
    rank-3 parametric equation with the full revolution excitation). Misaligned spur pair
    (f_ma = 10 µm, b = 40 mm, S = 3 slices, tilt on k_t = 2e5 N·m/rad, ζ = 4 %), revolution
    lines of the mesh shared out to the slices by ``distribute`` (pinion clocked by 0.4 rad).

    * the three slice rows sit on mesh dimension 0, which owns the one shaft dimension "p";
    * the driver-bearing moment about the tilt axis t at the mesh line, its sidebands
      fe ± f_p and the once-per-revolution line agree with Newmark to 1e-5 relative of the
      largest of them (observed 1.6e-6);
    * the sum of the slices' mean mesh forces is the mesh load W.
    """
    k, b, kt, fma, inertia, load = 1.0e9, 0.04, 2.0e5, 10e-6, 2e-3, 2e4
    model, t = tilting_pair(3, k, b, kt, fma, inertia)
    system = assemble(model)
    k_lines, s_lines = revolution_lines(k, load)
    meshes = distribute(system, [per_mesh(system, k_lines, s_lines, load, 0.4)])
    assert [me.dimension for me in meshes] == [0, 0, 0]
    assert all(me.mesh_periods == Z and me.shaft == "p" for me in meshes)
    prob = reduced_problem(meshes, np.ones(1), 4, 2)
    assert prob.n_row == 3 and prob.lattice.n_mesh == 1 and prob.lattice.shafts == ("p",)
    bk, _ = bearing_load_operators(model)
    outputs = [OutputOperator("b", bk)]
    basis = modal_reduction(system, damping_ratio=ZETA)
    wt = np.sqrt((kt + k * b**2 / 12.0) / inertia)
    fe = np.array([0.55 * wt / (2.0 * np.pi)])
    hb = solve_harmonic_balance(system, meshes, fe, outputs,
                                SolverOptions(harmonics=4, shaft_harmonics=2), basis)
    assert hb.stable.all()
    nm = solve_newmark(system, meshes, fe, outputs,
                       SolverOptions(harmonics=4, shaft_harmonics=2, steps_per_period=200,
                                     richardson=True),
                       basis, stability="none", transient_time_constants=20)
    m_hb = np.einsum("c,scl->sl", t, hb.outputs["b"][:, 3:6])[0]
    m_nm = np.einsum("c,scl->sl", t, nm.outputs["b"][:, 3:6])[0]
    picks = [(1, 0), (1, 1), (1, -1), (0, 1), (2, 0)]
    got = np.array([m_hb[hb.line([n], [j])] for n, j in picks])
    ref = np.array([m_nm[nm.line([n], [j])] for n, j in picks])
    assert np.all(np.abs(ref) > 1e-3 * np.abs(ref).max())     # every picked line is excited
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-5 * np.abs(ref).max())
    zero = hb.line([0], [0])
    assert hb.mesh_force[0, :, zero].real.sum() == pytest.approx(load, rel=1e-9)


def test_distribute_shares_damping_and_keeps_the_clocking():
    """Kind: exact identity. The rows' damping c_r = s_r c_m rebuilds the mesh part of the
    assembled damping matrix, Σ_r c_r D_rᵀ D_r = C(c_m) − C(0), to 1e-12 relative; every row
    carries the clocked lines (phase e^{i i z₁ φ / P} on line i) times its share; slices of one
    mesh with different mesh_periods are refused."""
    model, _ = tilting_pair(4)
    mesh = dataclasses.replace(model.meshes[0], damping=350.0)
    damped = dataclasses.replace(model, meshes=(mesh,))
    system = assemble(damped)
    c_mesh = (assemble(damped).damping - assemble(model).damping).toarray()
    k_lines, s_lines = revolution_lines(model.meshes[0].stiffness, 2e4)
    me = dataclasses.replace(per_mesh(system, k_lines, s_lines, 2e4), damping=350.0)
    rows = distribute(system, [clocked(me, 0.25, Z)])
    d = sp.csr_matrix(system.mesh_vectors).toarray()
    rebuilt = sum(r.damping * np.outer(d[i], d[i]) for i, r in enumerate(rows))
    assert np.abs(rebuilt - c_mesh).max() <= 1e-12 * np.abs(c_mesh).max()
    phase = np.exp(1j * np.arange(k_lines.size) * 0.25)
    for i, r in enumerate(rows):
        share = system.mesh_stiffness[i] / k_lines[0].real
        np.testing.assert_allclose(r.stiffness_lines, share * k_lines * phase, rtol=1e-13)
    bad = [rows[0], dataclasses.replace(rows[1], mesh_periods=1)] + rows[2:]
    with pytest.raises(ValueError, match="differ in mesh_periods or shaft"):
        reduced_problem(bad, np.ones(1), 2, 1)
