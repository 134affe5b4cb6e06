"""The per-speed lattice receptances evaluated once per distinct frequency |ω| and mapped back
(x(−ω) = conj x(ω)) against their evaluation at every lattice point."""

from __future__ import annotations

import numpy as np
import pytest

import pipeline.dynamics.receptances as rec
from pipeline.dynamics import OutputOperator, mesh_excitations, modal_reduction
from pipeline.dynamics.harmonic_balance import solve_harmonic_balance
from pipeline.dynamics.options import SolverOptions
from pipeline.dynamics.spectral import solve_spectral
from pipeline.fem import assemble, bearing_load_operators
from pipeline.fem.examples import gear_chain


def _every_point(prob, om):
    """The uncached grouping: every lattice point its own frequency, signed, no conjugation
    (the receptances at every ω_k as before the cache)."""
    p = om.shape[1]
    return [(om[i].copy(), np.arange(p), np.zeros(p, bool)) for i in range(om.shape[0])]


@pytest.mark.parametrize("reduction", ["modal", "direct"])
@pytest.mark.parametrize("solver", [solve_harmonic_balance, solve_spectral])
def test_distinct_frequency_receptances_equal_every_point(monkeypatch, solver, reduction):
    """Second method: the receptances at every lattice point (signed ω_k, no conjugation)
    against the cached path (each distinct |ω| once per speed, conjugated for ω < 0) on a
    4-shaft, 3-mesh chain (gear_chain, Rayleigh damping, so the modal path is the per-speed
    one with the projected damping) with gyroscopic terms (shaft speeds halving from stage to
    stage, signs alternating), commensurate mesh frequencies fe = (4, 2, 1) fe₃ and N = 2
    (125 lattice points, 15 distinct |ω|), 3 speeds: DTE, mesh-force and bearing-load lines
    agree within 1e-12 of the largest line, for the harmonic balance and the spectral
    iteration, modal and direct; the cached path evaluates ≤ 15 frequencies per speed (so the
    check is not void) and gyroscopics change the bearing lines by > 1e-6 of the largest."""
    model, _ = gear_chain(n_shafts=4, elements_per_shaft=8, helix_angle_deg=15.0)
    system = assemble(model, rayleigh_mass=100.0, rayleigh_stiffness=1.6e-6)
    n_mesh = len(system.mesh_stiffness)
    assert n_mesh == 3
    kbar = np.asarray(system.mesh_stiffness, float)
    meshes = mesh_excitations(system, [k * np.array([1.0, 0.1, 0.03]) for k in kbar],
                              [[3e-6, 1e-6, 4e-7]] * n_mesh)
    outs = [OutputOperator("bearing", *bearing_load_operators(model))]
    omega0 = np.array([400.0, 900.0, 1500.0])                   # input shaft [rad/s]
    spin = {f"shaft{k}": (-0.5) ** k * omega0 for k in range(4)}
    teeth = 20
    fe = np.stack([teeth * omega0 * 0.5**k / (2 * np.pi) for k in range(3)], axis=1)
    opts = SolverOptions(harmonics=2, reduction=reduction)
    evaluated = []
    plain = rec.receptances

    def counting(system_, omega, *args, **kwargs):
        evaluated.append(np.asarray(omega).size)
        return plain(system_, omega, *args, **kwargs)

    def solve(spin_):
        basis = modal_reduction(system, max_frequency=30e3) if reduction == "modal" else None
        return solver(system, meshes, fe, outs, opts, basis, shaft_speeds=spin_,
                      stability="none")

    monkeypatch.setattr(rec, "receptances", counting)
    cached = solve(spin)
    assert evaluated and max(evaluated) <= 15
    monkeypatch.setattr(rec, "_distinct_frequencies", _every_point)
    evaluated.clear()
    ref = solve(spin)
    assert min(evaluated) == 125
    for new, old in ((cached.dte, ref.dte), (cached.mesh_force, ref.mesh_force),
                     (cached.outputs["bearing"], ref.outputs["bearing"])):
        np.testing.assert_allclose(new, old, rtol=0, atol=1e-12 * np.abs(old).max())
    still = solve(None)
    change = np.abs(ref.outputs["bearing"] - still.outputs["bearing"]).max()
    assert change > 1e-6 * np.abs(ref.outputs["bearing"]).max()


def test_distinct_frequencies_group_by_integer_weights():
    """Invariant: with integer lattice weights the groups are |k·w| (the same for every speed),
    each group's |ω| is the |ω| of every member to round-off, and a point and its mirror −k
    share a group with opposite signs; without weights, bitwise-equal |ω| are grouped."""
    from types import SimpleNamespace

    from pipeline.dynamics.lattice import build_lattice

    lat = build_lattice(3, 2, weights=np.array([4, 2, 1]))
    prob = SimpleNamespace(lattice=lat)                 # only the lattice is read
    fe = np.array([[400.0, 200.0, 100.0], [1234.5, 617.25, 308.625]])
    om = 2 * np.pi * lat.frequencies(fe)
    om[np.abs(om) < 1e-9 * np.abs(om).max()] = 0.0
    groups = rec._distinct_frequencies(prob, om)
    key = np.abs(lat.points @ np.array([4, 2, 1]))
    for i, (freqs, inv, neg) in enumerate(groups):
        assert freqs.size == np.unique(key).size == 15
        np.testing.assert_array_equal(inv, np.unique(key, return_inverse=True)[1].ravel())
        np.testing.assert_allclose(freqs[inv], np.abs(om[i]), rtol=1e-14, atol=0)
        np.testing.assert_array_equal(inv, inv[lat.negative])
        np.testing.assert_array_equal(neg, om[i] < 0)
    plain = SimpleNamespace(lattice=build_lattice(3, 2))
    freqs, inv, _ = rec._distinct_frequencies(plain, om[:1])[0]
    np.testing.assert_array_equal(freqs[inv], np.abs(om[0]))
    assert freqs.size == np.unique(np.abs(om[0])).size
