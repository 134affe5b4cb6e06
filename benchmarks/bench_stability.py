"""Parametric-stability check: cost against the harmonic-balance solve, and the 2-DoF tongue
edges by an independent DOP853 monodromy (prints figures, never asserts times).

    python benchmarks/bench_stability.py [--no-dop853]

1. 60-DoF spur model (``two_shaft_helical(elements=2, helix_angle_deg=0)``), tabulated mesh
   stiffness (single/double contact, contact ratio 1.6, ±30 %, 40 Fourier lines; STE W/k(t)),
   light bearing damping (2 kN·s/m radial) + 0.5 % modal, gyroscopic terms at each speed,
   300 speeds, N = 40: harmonic balance (stability off) against the stability check
   (Magnus monodromy at every speed) and against the old screen + DOP853 confirmation
   (timed on one speed).
2. Default study (case ``realistic``, 955 N·m, two meshes fe₂/fe₁ = 23/65: common period
   65 spur-mesh periods), the response stage: solve against stability check.
3. Spur pair in torsion, ε = 0.4 pure sine, ζ = 0.004: edges of the second-order tongue by
   DOP853 (rtol 1e-11, physical coordinates, brentq to 1e-6) against the Magnus monodromy.
4. Default study, case ``designed`` (analytic stiffness: 64 spur lines with a 1/n tail, 24
   modes), 955 N·m, 12 speeds 4000–6300 rpm: the stability check with its step-error
   control (the default) against three steps per significant harmonic and 32 per period at
   least without control (the rule before): CPU time, steps, largest difference of the
   margin and the error estimate.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from pipeline.dynamics import mesh_excitations, modal_reduction, solve_harmonic_balance
from pipeline.dynamics import stability as stab
from pipeline.dynamics.monodromy import floquet_margin
from pipeline.dynamics.options import SolverOptions
from pipeline.fem import assemble
from pipeline.fem.examples import two_shaft_helical

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "dynamics"))


def spur60(n_lines: int = 40, eps: float = 0.3, bearing_c: float = 2e3):
    model, _ = two_shaft_helical(elements=2, helix_angle_deg=0.0)
    cb = np.diag([bearing_c, bearing_c, 0.3 * bearing_c, 0.0, 0.0, 0.0])
    model = dataclasses.replace(model, bearings=[dataclasses.replace(b, damping=cb)
                                                 for b in model.bearings])
    system = assemble(model)
    kbar = system.mesh_stiffness[0]
    x = np.arange(512) / 512
    k_t = kbar * (1 + eps * np.where(x < 0.6, 0.4, -0.6))
    ck = np.fft.rfft(k_t) / 512
    cs = np.fft.rfft(5e3 / k_t) / 512
    meshes = mesh_excitations(system, [np.concatenate([[kbar], 2 * ck[1:n_lines + 1]])],
                              [np.concatenate([[cs[0].real], 2 * cs[1:n_lines + 1]])])
    basis = modal_reduction(system)
    basis = dataclasses.replace(basis, damping_matrix=basis.damping_matrix
                                + np.diag(2 * 0.005 * basis.omega))
    return system, meshes, basis


def part1(dop853: bool) -> None:
    system, meshes, basis = spur60()
    fe = np.linspace(300.0, 9000.0, 300)
    speeds = {s: 2 * np.pi * fe / (30 if s == "pinion" else 60) for s in basis.gyroscopic}
    t = time.perf_counter()
    solve_harmonic_balance(system, meshes, fe, options=SolverOptions(harmonics=40), basis=basis,
                           shaft_speeds=speeds, stability="none")
    t_hb = time.perf_counter() - t
    t = time.perf_counter()
    chk = stab.check_stability(basis, meshes, fe, "monodromy", speeds)
    t_st = time.perf_counter() - t
    fm = floquet_margin(basis, meshes, system.mesh_vectors, fe, speeds)
    print(f"[1] 60 DoF spur, 40 lines, 300 speeds: harmonic balance (N = 40, gyroscopic) "
          f"{t_hb:.2f} s = {1e3 * t_hb / 300:.1f} ms/speed; stability (monodromy, "
          f"{chk.modes.size} modes, {fm.steps.min()}-{fm.steps.max()} steps) {t_st:.2f} s = "
          f"{1e3 * t_st / 300:.1f} ms/speed; ratio {t_st / t_hb:.2f}; "
          f"{int(chk.unstable.sum())} unstable; margin {np.nanmin(chk.margin):.3g} to "
          f"{np.nanmax(chk.margin):.3g}")
    flags, _ = stab.stability_screen(basis, meshes, fe)
    print(f"    old screen flags {int(flags.sum())} of 300 speeds")
    if dop853:
        s = int(np.argmax(chk.margin))
        one = {k: v[s:s + 1] for k, v in speeds.items()}
        t = time.perf_counter()
        ref = stab.check_stability(basis, meshes, fe[s:s + 1], "floquet", one)
        t_fl = time.perf_counter() - t
        print(f"    DOP853 Floquet (12 modes) at the least stable speed {fe[s]:.0f} Hz: "
              f"{t_fl:.1f} s (margin {ref.margin[0]:.4g}; monodromy {chk.margin[s]:.4g})")


def part2() -> None:
    from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
    from pipeline.stages import response
    from pipeline.stages.basis import compute_basis
    from pipeline.stages.model import compute_model
    from pipeline.stages.response import compute_response
    from pipeline.stages.ste import compute_ste
    from pipeline.stages.stiffness import compute_stiffness
    from pipeline.study.cases import prepare_study
    from pipeline.study.slices import basis_slice, response_slice, ste_slice

    study = prepare_study(load_yaml(DEFAULT_CONFIG_PATH),
                              DEFAULT_CONFIG_PATH.parent)
    case = study.case("realistic")
    lines = {m: compute_stiffness(compute_ste(ste_slice(case, m, "955")))
             for m in case.meshes}
    model_ds = compute_model(case.config, lines, 955.0, case.name)
    basis_ds = compute_basis(basis_slice(case, "955"), model_ds)
    piece = response_slice(case, "955", case.speed_blocks[-1].name)
    piece["block"] = {**piece["block"], "num": 32}
    spent, solved = [], []
    original, solver = stab.check_stability, response.SOLVERS["harmonic_balance"]

    def timed(*args, **kwargs):
        start = time.perf_counter()
        out = original(*args, **kwargs)
        spent.append((time.perf_counter() - start, out.modes.size))
        return out

    def timed_solve(*args, **kwargs):
        start = time.perf_counter()
        out = solver(*args, **kwargs)
        solved.append(time.perf_counter() - start)
        return out

    # the response stage calls its solvers through its SOLVERS table: patch that
    stab.check_stability, response.SOLVERS["harmonic_balance"] = timed, timed_solve
    try:
        start = time.perf_counter()
        ds = compute_response(piece, model_ds, basis_ds)
        total = time.perf_counter() - start
    finally:
        stab.check_stability, response.SOLVERS["harmonic_balance"] = original, solver
    t_st, modes = spent[-1]
    n = ds.sizes["speed"]
    t_hb = sum(solved)
    print(f"[2] response stage, default study (realistic, 955 N*m, {n} speeds): total "
          f"{total:.2f} s; harmonic balance (gyroscopic) {t_hb:.2f} s = "
          f"{1e3 * t_hb / n:.0f} ms/speed; stability check {t_st:.2f} s = "
          f"{1e3 * t_st / n:.0f} ms/speed ({modes} modes, 65 spur periods per common period); "
          f"ratio {t_st / t_hb:.2f}; margin {ds['stability_margin'].min().item():.3g} to "
          f"{ds['stability_margin'].max().item():.3g}")


def part3() -> None:
    from test_stability import _dop853_pair, _edges, _pair

    system, meshes, fn, c = _pair()
    t = time.perf_counter()
    lo, hi = _edges(system, modal_reduction(system), meshes, 0.985, 0.94, 1.03, fn)
    t_m = time.perf_counter() - t

    def excess(x):
        return _dop853_pair(x * fn, 0.4, c) - 1.0

    t = time.perf_counter()
    ref = (brentq(excess, 0.94, 0.985, xtol=1e-6), brentq(excess, 0.985, 1.03, xtol=1e-6))
    t_d = time.perf_counter() - t
    print(f"[3] 2-DoF pair, ε = 0.4, ζ = 0.004: unstable for fe/fn in ({ref[0]:.5f}, "
          f"{ref[1]:.5f}) by DOP853 ({t_d:.1f} s), ({lo:.5f}, {hi:.5f}) by the Magnus "
          f"monodromy ({t_m:.2f} s); deviation {abs(lo / ref[0] - 1):.1e}, "
          f"{abs(hi / ref[1] - 1):.1e}")


def part4() -> None:

    from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
    from pipeline.dynamics import monodromy
    from pipeline.stages.basis import compute_basis
    from pipeline.stages.model import compute_model
    from pipeline.stages.response import compute_response
    from pipeline.stages.ste import compute_ste
    from pipeline.stages.stiffness import compute_stiffness
    from pipeline.study.cases import prepare_study
    from pipeline.study.slices import basis_slice, response_slice, ste_slice

    study = prepare_study(load_yaml(DEFAULT_CONFIG_PATH), DEFAULT_CONFIG_PATH.parent)
    case = study.case("designed")
    lines = {m: compute_stiffness(compute_ste(ste_slice(case, m, "955"))) for m in case.meshes}
    model_ds = compute_model(case.config, lines, 955.0, case.name)
    basis_ds = compute_basis(basis_slice(case, "955"), model_ds)
    piece = response_slice(case, "955", case.speed_blocks[-1].name)
    piece["block"] = {"name": "bench", "start": 4000.0, "stop": 6300.0, "num": 12}
    original = stab.floquet_margin
    rules = {"error control (default)": {},
             "3 steps per harmonic, no control": dict(steps_per_harmonic=3, min_steps=32,
                                                      refinements=0, checks=1)}
    seen, margins = {}, {}
    try:
        for name, kw in rules.items():
            def run(*args, kw=kw, name=name, **kwargs):
                out = original(*args, **{**kwargs, **kw})
                seen[name] = out
                return out
            stab.floquet_margin = run
            start = time.process_time()
            ds = compute_response(piece, model_ds, basis_ds)
            spent = time.process_time() - start
            margins[name] = ds["stability_margin"].values
            fm = seen[name]
            print(f"[4] designed, 955 N*m, 12 speeds, {name}: response stage {spent:.1f} s CPU, "
                  f"{int(fm.steps.max())} steps per common period, {fm.modes.size} modes, "
                  f"error estimate {float(fm.error.max()):.2g}")
    finally:
        stab.floquet_margin = original
    a, b = margins.values()
    print(f"    margin {np.nanmin(b):.4g} to {np.nanmax(b):.4g}; largest difference "
          f"{np.nanmax(np.abs(a - b)):.2g} (relative {np.nanmax(np.abs(a - b) / np.abs(b)):.2g}); "
          f"{monodromy.__name__}.floquet_margin")


if __name__ == "__main__":
    with_dop853 = "--no-dop853" not in sys.argv
    part3()
    part1(with_dop853)
    part2()
    part4()
