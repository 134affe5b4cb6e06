"""Dynamic-response solver timings (prints figures, never asserts times).

    python benchmarks/bench_response.py

Model: ``pipeline.fem.examples.gear_chain(3, 16)`` — 3 shafts, 306 DoF, 2 helical meshes; tooth
counts 41 / 19 on the middle shaft (fe2/fe1 = 19/41), 3 stiffness and 3 STE lines per mesh,
modal damping 2 %, all 305 elastic modes + static residual, 36 bearing-load rows as outputs,
6 harmonics per mesh (2-D lattice of 169 points).

Figures: modal-basis set-up, seconds per speed point of the default solver (one point alone,
and within a 1,000-speed sweep), the direct (sparse Z(ω)) path, the Newmark reference on one
point (100 and 200 steps per period of the fastest mesh, Richardson-extrapolated — 200 steps
alone deviate by 1.5 % on a near-resonant second harmonic —, transient 5/(ζω)) with its
deviation from the harmonic balance and the time ratio, the whole ``response`` stage on the
default study (case ``realistic``, 955 N·m, 64 speeds: model rebuild, modes, solve, stability
check, dataset), and the peak resident memory.
"""

from __future__ import annotations

import resource
import time

import numpy as np

from pipeline.dynamics import OutputOperator, mesh_excitations, modal_reduction
from pipeline.dynamics import solve_harmonic_balance as hbm
from pipeline.dynamics.newmark import solve_newmark
from pipeline.dynamics.options import SolverOptions
from pipeline.fem import assemble, bearing_load_operators
from pipeline.fem.examples import gear_chain

TEETH = (41, 19)      # wheel and pinion of the middle shaft: fe_m = z_m f_shaft


def peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def setup():
    model, _ = gear_chain(3, 16)
    system = assemble(model)
    kb = system.mesh_stiffness
    k_lines = [k * np.array([1.0, 0.15, 0.05 * np.exp(0.5j), 0.02 * np.exp(1j)]) for k in kb]
    s_lines = [[2e-5, 1e-6 * np.exp(0.3j), 0.4e-6 * np.exp(0.8j), 0.15e-6 * np.exp(1.3j)],
               [2e-5, 0.8e-6 * np.exp(-0.2j), 0.3e-6, 0.1e-6 * np.exp(0.4j)]]
    meshes = mesh_excitations(system, k_lines, s_lines)
    bk, bc = bearing_load_operators(model)
    return model, system, meshes, [OutputOperator("bearing", bk, bc)]


def main() -> None:
    t = time.perf_counter()
    model, system, meshes, outputs = setup()
    print(f"model: {system.mass.shape[0]} DoF, {len(meshes)} meshes, "
          f"{outputs[0].n_rows} output rows; assembly {time.perf_counter() - t:.3f} s")
    t = time.perf_counter()
    basis = modal_reduction(system, damping_ratio=0.02)
    print(f"modal reduction: {basis.n_modes} modes + residual, {time.perf_counter() - t:.3f} s")
    f_shaft = np.linspace(5.0, 100.0, 1000)                     # Hz
    fe = f_shaft[:, None] * np.array(TEETH, float)[None]
    kw = dict(options=SolverOptions(harmonics=6), basis=basis)

    hbm(system, meshes, fe[:2], outputs, **kw)                  # warm-up
    times = []
    for i in range(5):
        t = time.perf_counter()
        hbm(system, meshes, fe[100 * i:100 * i + 1], outputs, stability="none", **kw)
        times.append(time.perf_counter() - t)
    print(f"harmonic balance, one speed point alone: {1e3 * np.median(times):.2f} ms "
          "(median of 5, stability screen off)")
    t = time.perf_counter()
    r = hbm(system, meshes, fe, outputs, stability="none", **kw)
    dt = time.perf_counter() - t
    print(f"harmonic balance, 1,000-speed sweep: {dt:.2f} s ({1e3 * dt / fe.shape[0]:.2f} ms "
          f"per speed point), {r.n_line} lines; peak RSS {peak_mb():.0f} MB")
    t = time.perf_counter()
    r = hbm(system, meshes, fe, outputs, **kw)
    dt = time.perf_counter() - t
    print(f"  same sweep with the stability check (Magnus monodromy at every speed): "
          f"{dt:.2f} s, "
          f"{int((~r.stable).sum())} unstable speed(s)")
    t = time.perf_counter()
    hbm(system, meshes, fe[:20], outputs, SolverOptions(harmonics=6, reduction="direct"),
        stability="none")
    dt = time.perf_counter() - t
    print(f"direct sparse path (per-speed Z(ω) LU, for gyroscopics): {1e3 * dt / 20:.1f} ms "
          "per speed point (20 points)")

    point = fe[450:451]                                          # shaft 48 Hz
    t = time.perf_counter()
    ref = hbm(system, meshes, point, outputs, stability="none", **kw)
    t_hb = time.perf_counter() - t
    t = time.perf_counter()
    nm = solve_newmark(system, meshes, point, outputs,
                       SolverOptions(harmonics=6, steps_per_period=100, richardson=True), basis)
    t_nm = time.perf_counter() - t
    err, fb = [], []
    for m in range(len(meshes)):
        for order in (1, 2, 3):
            j = ref.line(order * np.eye(len(meshes), dtype=int)[m])
            err.append(abs(nm.dte[0, m, j] / ref.dte[0, m, j] - 1))
            fb.append(np.linalg.norm(nm.outputs["bearing"][0, :, j]
                                     - ref.outputs["bearing"][0, :, j])
                      / np.linalg.norm(ref.outputs["bearing"][0, :, j]))
    d = nm.diagnostics
    print(f"Newmark reference (modal, 100 and 200 steps per fe1 period + Richardson; "
          f"{int(d['steps'][0])} steps in the finer run, "
          f"{float(d['simulated_time'][0]):.3f} s simulated): {t_nm:.2f} s; deviation from HB "
          f"on DTE lines 1-3: {100 * max(err):.3f} %, bearing lines 1-3: {100 * max(fb):.3f} %")
    print(f"  time ratio Newmark / harmonic balance (one point): {t_nm / t_hb:.0f}")
    stage_seconds, n_speed = response_stage()
    print(f"response stage, default study (realistic, 955 N*m, {n_speed} speeds): "
          f"{stage_seconds:.2f} s (best of 3)")
    print(f"peak RSS {peak_mb():.0f} MB")


def response_stage(n_speed: int = 64) -> tuple[float, int]:
    """Seconds (best of 3) of :func:`pipeline.stages.response.compute_response` on the default
    study."""
    from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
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
    piece["block"] = {**piece["block"], "num": n_speed}
    best = np.inf
    for _ in range(3):
        start = time.perf_counter()
        compute_response(piece, model_ds, basis_ds)
        best = min(best, time.perf_counter() - start)
    return best, n_speed


if __name__ == "__main__":
    main()
