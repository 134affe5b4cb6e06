"""Reference solver: Newmark average acceleration with Woodbury mesh updates (docs/solvers.md §4).

Average acceleration (β = 1/4, γ = 1/2, unconditionally stable, no numerical damping) on
either the modal system (all or some modes of the mean system; ``reduction="modal"``) or the
full sparse system (``reduction="direct"``; :class:`~pipeline.dynamics.options.SolverOptions`).
The effective matrix A(t) = A₀ + Σ_m δk_m(t) D_mᵀ D_m with
A₀ = K̄ + M/(βΔt²) + γC/(βΔt) is factored once; each step applies the rank-n_mesh update by
the Woodbury identity (Sherman–Morrison for one mesh):

    A(t)⁻¹ r = A₀⁻¹ r − U (I + diag(δk) D U)⁻¹ diag(δk) D A₀⁻¹ r,   U = A₀⁻¹ Dᵀ.

Start from the static solution of the mean system; discard a transient of
``transient_time_constants`` / (ζ ω) of the lowest mode carrying mesh energy (default 5,
rounded up to whole common periods); then harmonics come from an exact number of common
periods by a DFT on the absolute sample times t_n (this is the phase correction of
docs/solvers.md §4: samples start one Δt after a period boundary). Steps per period of the
fastest mesh (``steps_per_period``): ≥ 200 (default; docs/solvers.md §4: 200 steps give
0.03–0.1 % on harmonic 1 and 0.3–0.4 % on harmonic 2). The modal path carries no residual
correction: keep all modes (default) for a reference.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .lattice import as_speed_mesh, common_period, mesh_frequency_ratios
from .model import (
    MeshExcitation,
    ModalReduction,
    OutputOperator,
    mesh_damping_force,
    modal_reduction,
    output_stack,
    row_dimensions,
    static_pinv,
)
from .options import DEFAULT_OPTIONS, SolverOptions
from .receptances import modal_damping
from .reduced_problem import reduced_problem
from .result import Response, line_response, static_offset
from .stability import ParametricInstability, unstable_speeds

__all__ = ["solve_newmark", "transient_time"]

BETA, GAMMA = 0.25, 0.5


def transient_time(basis: ModalReduction, time_constants: float = 5.0,
                   rho_min: float = 1e-8) -> float:
    """Transient to discard [s]: time_constants / (ζ_j ω_j) of the lowest mode with mesh
    strain-energy ratio ρ_j > ``rho_min`` (docs/solvers.md §4 rule ≳ 5/(ζ ω_min))."""
    rho = basis.energy_ratio.max(axis=1) if basis.energy_ratio.size else np.zeros(0)
    zeta = basis.damping_ratios if basis.damping_matrix is None else (
        np.diag(basis.damping_matrix) / (2.0 * basis.omega))
    idx = np.flatnonzero(rho > rho_min)
    if idx.size == 0:
        return 0.0
    j = idx[0]
    if zeta[j] <= 0:
        raise ValueError(f"mode {j} ({basis.frequencies[j]:.4g} Hz) is undamped: no steady state")
    return float(time_constants / (zeta[j] * basis.omega[j]))


def _series(lines: np.ndarray, omega: np.ndarray, t: np.ndarray, periods: int = 1) -> np.ndarray:
    """Re Σ_i X_i e^{i (i/P) ω t} for ω (S,), t (S, K) → (S, K) (P = ``periods``: the lines
    span P mesh periods, see ``MeshExcitation.mesh_periods``)."""
    n = np.arange(lines.size) / periods
    return np.real(np.exp(1j * (omega[:, None, None] * t[..., None]) * n) @ lines)


def solve_newmark(
    system,
    meshes: Sequence[MeshExcitation],
    mesh_frequencies: np.ndarray,
    outputs: Sequence[OutputOperator] = (),
    options: SolverOptions = DEFAULT_OPTIONS,
    basis: ModalReduction | None = None,
    *,
    transient: float | None = None,
    transient_time_constants: float = 5.0,
    record_periods: int = 1,
    stability: str = "monodromy",
    static_load: np.ndarray | None = None,
    shaft_speeds: dict | None = None,
    periodic_tol: float = 0.05,
) -> Response:
    """Periodic steady state by Newmark time integration, as line spectra (same
    :class:`~pipeline.dynamics.result.Response` as the harmonic balance).

    Parameters
    ----------
    system, meshes, mesh_frequencies, outputs : as :func:`solve_harmonic_balance`
        (fe_m [Hz], (n_speed, n_mesh))
    options : :class:`~pipeline.dynamics.options.SolverOptions`; read here: ``harmonics`` N of
        the reported lattice lines (|k_m| ≤ N) and ``shaft_harmonics`` J of the reported shaft
        orders (|j_s| ≤ J; None: all the excitation carries; the integration itself uses every
        excitation line), ``reduction`` ("modal": modal coordinates, speeds integrated
        together; "direct": sparse LU of the full system once per speed, physical C(Ω)),
        ``steps_per_period`` (time steps per period of the fastest mesh, ≥ 200 recommended),
        ``richardson`` (run with ``steps_per_period`` and twice as many and extrapolate the
        lines, X = (4 X_2n − X_n)/3, the average-acceleration error being O(Δt²); the
        estimated error of X_2n, |X_2n − X_n|/3, goes to ``diagnostics["error_estimate"]``,
        per output name) and ``gyroscopic``
    basis : modal reduction (reduction "modal"; None: all modes of the mean system); also sets
        the transient length
    transient : simulated time discarded [s]; None: ``transient_time_constants``/(ζ ω) of the
        lowest mesh-excited mode (:func:`transient_time`)
    record_periods : common periods used for the DFT [1]
    shaft_speeds : Ω_s [rad/s] per shaft name, each (n_speed,): gyroscopic terms Ω_s G_s
        (projected on the basis in modal space, physical in full space)
    static_load : applied load F (n_dof,) [N, N·m]: adds K̄⁺(F − Σ W_m D_mᵀ) to the 0 Hz
        output lines, as in the harmonic balance
    stability : "monodromy", "screen", "floquet" or "none" as for the harmonic balance
        (checked before integrating); unstable speeds
        raise :class:`~pipeline.dynamics.stability.ParametricInstability` (a time series there
        grows without bound and has no steady state)
    periodic_tol : tolerance of the periodicity check [1] (:func:`periodicity`): speeds whose
        last two common periods differ by more than this fraction of the DTE fluctuation, or
        whose period-to-period change grows (parametric growth, detected at any rate), get
        ``stable`` False, a reason and NaN amplitudes — a growing integration is never returned
        as a steady state. The default 5 % tolerates the remnant of a non-synchronous free
        transient after 5 time constants (e⁻⁵ ≈ 0.7 % of its start, up to twice that between
        periods); ``diagnostics["period_change"]`` gives the measured change per speed

    ``diagnostics`` holds dt [s], steps, transient [s], simulated time [s] per speed.
    """
    steps_per_period = options.steps_per_period
    if options.richardson:
        kw = dict(basis=basis, transient=transient,
                  transient_time_constants=transient_time_constants,
                  record_periods=record_periods, stability=stability,
                  static_load=static_load, shaft_speeds=shaft_speeds,
                  periodic_tol=periodic_tol)
        single = dataclasses.replace(options, richardson=False)
        r1 = solve_newmark(system, meshes, mesh_frequencies, outputs, single, **kw)
        r2 = solve_newmark(system, meshes, mesh_frequencies, outputs,
                           dataclasses.replace(single, steps_per_period=2 * steps_per_period),
                           **kw)

        def extra(a, b):
            return (4.0 * b - a) / 3.0

        est = {k: np.abs(r2.outputs[k] - r1.outputs[k]) / 3.0 for k in r2.outputs}
        est["dte"] = np.abs(r2.dte - r1.dte) / 3.0
        est["mesh_force"] = np.abs(r2.mesh_force - r1.mesh_force) / 3.0
        diag = dict(r2.diagnostics, richardson=(steps_per_period, 2 * steps_per_period),
                    error_estimate=est)
        stable = r1.stable & r2.stable
        why = tuple(b or a for a, b in zip(r1.stability_reason, r2.stability_reason,
                                           strict=True))
        return dataclasses.replace(
            r2, stable=stable, stability_reason=why, dte=extra(r1.dte, r2.dte),
            mesh_force=extra(r1.mesh_force, r2.mesh_force),
            outputs={k: extra(r1.outputs[k], r2.outputs[k]) for k in r2.outputs},
            diagnostics=diag, method=r2.method + "+richardson")
    dims = row_dimensions(meshes)
    fe = as_speed_mesh(mesh_frequencies, int(dims.max()) + 1)
    ratios = mesh_frequency_ratios(fe)
    prob = reduced_problem(meshes, ratios, options.harmonics, options.shaft_harmonics)
    if basis is None:
        basis = modal_reduction(system)
    shaft_speeds = options.spin(shaft_speeds)
    space = options.reduction
    if stability != "none":
        bad, why = unstable_speeds(basis, meshes, fe, mode=stability,
                                   shaft_speeds=shaft_speeds)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise ParametricInstability(f"no steady state at speed index(es) "
                                        f"{np.flatnonzero(bad).tolist()}: {why[i]}")
    t_tr = transient_time(basis, transient_time_constants) if transient is None else transient
    periods = np.array([common_period(f) for f in _base_frequencies(meshes, fe, dims)])
    rmax = float(np.max(ratios))
    per_common = np.rint(periods * fe[:, 0] * rmax).astype(int)   # fastest-mesh periods
    n_c = steps_per_period * per_common                          # steps per common period
    dt = periods / n_c
    n_tr = np.ceil(t_tr / periods).astype(int)
    n_periods = max(int(np.max(n_tr)), 1) + record_periods      # ≥ 1 period to compare with
    omega_m = 2.0 * np.pi * fe[:, dims]                          # (S, R): each row's mesh
    if space == "modal":
        cl = [modal_damping(basis, {k: float(np.asarray(v).ravel()[i])
                                    for k, v in (shaft_speeds or {}).items()})
              for i in range(fe.shape[0])]
        cms = None
        if any(x is not None for x in cl):
            diag = np.diag(2.0 * basis.damping_ratios * basis.omega)
            cms = np.stack([diag if x is None else x for x in cl])
        rec = _run_modal(system, basis, meshes, omega_m, outputs, dt, n_c, n_periods,
                         record_periods, cms)
    else:
        rec = [_run_full(system, basis, meshes, omega_m[i:i + 1], outputs, dt[i], n_c[i],
                         n_periods, record_periods,
                         {k: float(np.asarray(v).ravel()[i])
                          for k, v in (shaft_speeds or {}).items()})
               for i in range(fe.shape[0])]
        rec = tuple(np.concatenate([r[k] for r in rec]) for k in range(4))
    t_rec, dte_t, out_t, diff = rec                              # (S,K), (S,K,M), (S,K,R)
    periodic, change, why = periodicity(dte_t, diff, periodic_tol)
    dead = ~np.isfinite(change)                                  # diverged: lines are NaN
    dte_t[dead] = 0.0
    out_t[dead] = 0.0
    # mesh force time series W + k (Dq − δ_s)
    force_t = np.empty_like(dte_t)
    for m, me in enumerate(meshes):
        k = _series(me.stiffness_lines, omega_m[:, m], t_rec, me.mesh_periods)
        s = _series(me.ste_lines, omega_m[:, m], t_rec, me.mesh_periods)
        force_t[..., m] = prob.loads[m] + k * (dte_t[..., m] - s)
    groups = prob.groups
    freqs = fe[:, :1] * groups.relative_frequency[None]          # (S, L)
    kern = np.exp(-2j * np.pi * freqs[:, None, :] * t_rec[..., None])   # (S, K, L)
    scale = np.where(groups.relative_frequency == 0, 1.0, 2.0) / t_rec.shape[1]

    def dft(x):  # (S, K, C) -> (S, C, L)
        return np.einsum("skc,skl->scl", x, kern) * scale

    dte = dft(dte_t)
    mf = dft(force_t) + mesh_damping_force(meshes, freqs, dte)
    outs = dft(out_t)
    offset = static_offset(system, meshes, static_load, outputs, basis.rigid)
    if offset is not None:
        outs[:, :, int(np.flatnonzero(groups.relative_frequency == 0)[0])] += offset[None]
    res = {}
    r0 = 0
    for o in outputs:
        res[o.name] = outs[:, r0:r0 + o.n_rows]
        r0 += o.n_rows
    diag = {"dt": dt, "steps": n_periods * n_c, "steps_per_common_period": n_c,
            "transient": n_tr * periods, "simulated_time": n_periods * periods,
            "reduction": space}
    diag["period_change"] = change
    bad = ~periodic
    if bad.any():
        dte[bad] = np.nan
        mf[bad] = np.nan
        for v in res.values():
            v[bad] = np.nan
    resp = line_response(prob, freqs, fe, dte, mf, res, f"newmark/{space}", diag)
    return dataclasses.replace(resp, stable=periodic, stability_reason=tuple(why))


def _watched(n_periods: int, shape: tuple) -> tuple[set, dict]:
    """Common periods whose DTE the integration keeps for :func:`periodicity` (the pair ending
    at p_mid = n_periods // 2 and the last pair) and their buffers (S, n_c, M)."""
    mid = max(1, n_periods // 2)
    watch = {mid - 1, mid, n_periods - 2, n_periods - 1}
    return watch, {p: np.zeros(shape) for p in watch}


def _period_changes(buf: dict, n_periods: int) -> np.ndarray:
    """d_p = max |δ(t) − δ(t − T)| over period p, for p_mid and the last period (others 0)
    (S, n_periods) [m]."""
    first = next(iter(buf.values()))
    diff = np.zeros((first.shape[0], n_periods))
    for p in {max(1, n_periods // 2), n_periods - 1}:
        with np.errstate(invalid="ignore", over="ignore"):
            diff[:, p] = np.abs(buf[p] - buf[p - 1]).max(axis=(1, 2))
    return diff


def periodicity(dte_t: np.ndarray, diff: np.ndarray, tol: float
                ) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """Is the integration a periodic steady state? (periodic (S,) bool, change (S,) [1],
    reasons).

    dte_t : DTE samples of the recorded common periods (S, K, M) [m]; diff : d_p, the largest
    |δ(t) − δ(t − T)| over common period p (S, n_periods) [m], filled at p_mid and the last.
    With a the largest DTE fluctuation |δ − δ̄| of the recorded periods, the speed is not
    periodic when
    d_last > tol·a (the last periods do not repeat) or when d_last > 1e-8·a and d_last > d_mid,
    p_mid = n_periods // 2 (the period-to-period change grows instead of decaying as a
    transient does: parametric growth), or when a value is not finite (diverged).
    ``change`` = d_last / a.
    """
    ns = dte_t.shape[0]
    fin = np.all(np.isfinite(dte_t.reshape(ns, -1)), axis=1) & np.all(np.isfinite(diff), axis=1)
    with np.errstate(invalid="ignore", over="ignore"):
        fluct = np.abs(dte_t - dte_t.mean(axis=1, keepdims=True)).max(axis=(1, 2))
        scale = np.where(fluct > 0, fluct, np.abs(dte_t).max(axis=(1, 2)))
    last = diff[:, -1]
    mid = diff[:, max(1, diff.shape[1] // 2)]
    with np.errstate(divide="ignore", invalid="ignore"):
        change = np.where(scale > 0, last / scale, np.where(last > 0, np.inf, 0.0))
    grows = (change > 1e-8) & (last > mid) & (diff.shape[1] > 2)
    periodic = fin & (change <= tol) & ~grows
    why = []
    for s in range(ns):
        if not fin[s]:
            why.append("time integration diverged (non-finite values): no steady state")
        elif not periodic[s]:
            why.append(f"time integration not periodic: the last two common periods differ by "
                       f"{change[s]:.3g} of the DTE fluctuation (tolerance {tol:g})"
                       + (f", growing ×{last[s] / mid[s]:.3g} since period "
                          f"{max(1, diff.shape[1] // 2)} (parametric growth)" if grows[s]
                          and mid[s] > 0 else "")
                       + ": no steady state")
        else:
            why.append("")
    return periodic, np.where(fin, change, np.inf), tuple(why)


def _base_frequencies(meshes, fe: np.ndarray, dims: np.ndarray) -> np.ndarray:
    """fe_m (one per mesh dimension) and, for mesh rows whose lines span P > 1 mesh periods,
    fe_d(r) / P (n_s, ·) [Hz]: the excitation repeats after the common period of these."""
    extra = [fe[:, d:d + 1] / me.mesh_periods for me, d in zip(meshes, dims, strict=True)
             if me.mesh_periods > 1]
    return np.concatenate([fe] + extra, axis=1)


def _tables(meshes, omega_m, dt, n_c):
    """δk_m and k_m δ_s,m at t = j Δt, j = 0…n_c−1: (S, n_c, M) [N/m], [N]."""
    s_count = omega_m.shape[0]
    nmax = int(np.max(n_c))
    t = (np.arange(nmax)[None, :] * np.atleast_1d(dt)[:, None])
    dk = np.zeros((s_count, nmax, len(meshes)))
    e = np.zeros_like(dk)
    for m, me in enumerate(meshes):
        k = _series(me.stiffness_lines, omega_m[:, m], t, me.mesh_periods)
        dk[..., m] = k - me.mean_stiffness
        e[..., m] = k * _series(me.ste_lines, omega_m[:, m], t, me.mesh_periods)
    return dk, e


def _coefficients(dt):
    a0 = 1.0 / (BETA * dt**2)
    a1 = GAMMA / (BETA * dt)
    a2 = 1.0 / (BETA * dt)
    a3 = 1.0 / (2.0 * BETA) - 1.0
    a4 = GAMMA / BETA - 1.0
    a5 = 0.5 * dt * (GAMMA / BETA - 2.0)
    return a0, a1, a2, a3, a4, a5


@np.errstate(over="ignore", invalid="ignore")  # a diverging speed is flagged, not a warning
def _run_modal(system, basis, meshes, omega_m, outputs, dt, n_c, n_periods, record_periods,
               cms=None):
    s_count = omega_m.shape[0]
    b = basis.mesh_modal                                        # (m, M)
    lam = basis.omega**2
    m = lam.size
    nm = b.shape[1]
    dense_c = cms                                               # (S, m, m) or None
    cd = 2.0 * basis.damping_ratios * basis.omega if dense_c is None else None
    dt = np.asarray(dt, float)
    a0, a1, a2, a3, a4, a5 = (np.broadcast_to(c, dt.shape)[:, None] for c in _coefficients(dt))
    if dense_c is None:
        a_inv = 1.0 / (lam[None] + a0 + a1 * cd[None])          # (S, m)
        u = a_inv[:, :, None] * b[None]                         # (S, m, M)
    else:
        amat = np.diag(lam)[None] + a0[:, :, None] * np.eye(m)[None] + a1[:, :, None] * dense_c
        a_inv = np.linalg.inv(amat)                             # (S, m, m)
        u = a_inv @ b[None]
    du = np.einsum("jm,sjn->smn", b, u)                         # (S, M, M)
    dk, e = _tables(meshes, omega_m, dt, n_c)
    a, bv = output_stack(outputs, basis.shapes.shape[0])
    aphi = np.asarray(a @ basis.shapes)
    bphi = np.asarray(bv @ basis.shapes)
    emean = e.mean(axis=1)                                      # (S, M)
    x = (emean @ b.T) / lam[None]                               # static start
    v = np.zeros_like(x)
    f0 = e[:, 0] @ b.T
    k0 = lam[None] * x + ((dk[:, 0] * (x @ b)) @ b.T)
    acc = f0 - k0 if dense_c is None else f0 - k0 - np.einsum("sij,sj->si", dense_c, v)
    eye = np.eye(nm)[None]
    n_c = np.asarray(n_c)
    total = n_periods * n_c
    n_rec = record_periods * n_c
    kmax = int(np.max(n_rec))
    t_rec = np.zeros((s_count, kmax))
    dte_t = np.zeros((s_count, kmax, nm))
    out_t = np.zeros((s_count, kmax, aphi.shape[0]))
    steps = int(np.max(total))
    if np.any(total != steps):
        raise ValueError("speed points need the same number of steps in one modal batch")
    start = steps - kmax
    rows = np.arange(s_count)
    fz = np.einsum("sjm,skm->skj", u, e) if dense_c is None else None  # A0⁻¹ Dᵀ e_j (S,K,m)
    if dense_c is None:
        # z = A0⁻¹ (F + M(a0 x + a2 v + a3 a) + C(a1 x + a4 v + a5 a)), diagonal: fold terms
        px, pv, pa = (a_inv * (c1 + c2 * cd[None])
                      for c1, c2 in ((a0, a1), (a2, a4), (a3, a5)))
    one = nm == 1
    period = int(n_c[0])
    watch, buf = _watched(n_periods, (s_count, period, nm))
    for step in range(1, steps + 1):
        j = step % n_c                                          # (S,)
        dkj = dk[rows, j]
        if dense_c is None:
            z = fz[rows, j] + px * x + pv * v + pa * acc
        else:
            rhs = e[rows, j] @ b.T + a0 * x + a2 * v + a3 * acc
            rhs = rhs + np.einsum("sij,sj->si", dense_c, a1 * x + a4 * v + a5 * acc)
            z = np.einsum("sij,sj->si", a_inv, rhs)
        dz = z @ b
        if one:
            x_new = z - u[:, :, 0] * (dkj * dz / (1.0 + dkj * du[:, :, 0]))
        else:
            coef = np.linalg.solve(eye + dkj[:, :, None] * du, (dkj * dz)[..., None])[..., 0]
            x_new = z - np.einsum("sjm,sm->sj", u, coef)
        acc_new = a0 * (x_new - x) - a2 * v - a3 * acc
        v = v + dt[:, None] * ((1.0 - GAMMA) * acc + GAMMA * acc_new)
        x, acc = x_new, acc_new
        p, i_p = divmod(step - 1, period)
        if p in watch:
            buf[p][:, i_p] = x @ b
        if step > start:
            i = step - start - 1
            t_rec[:, i] = step * dt
            dte_t[:, i] = x @ b
            out_t[:, i] = x @ aphi.T + v @ bphi.T
    return t_rec, dte_t, out_t, _period_changes(buf, n_periods)


@np.errstate(over="ignore", invalid="ignore")
def _run_full(system, basis, meshes, omega_m, outputs, dt, n_c, n_periods, record_periods,
              shaft_speeds=None):
    k = sp.csc_matrix(system.stiffness)
    mm = sp.csc_matrix(system.mass)
    c = sp.csc_matrix(system.damping)
    for name, om in (shaft_speeds or {}).items():
        c = c + float(om) * sp.csc_matrix(system.gyroscopic[name])
    d = sp.csr_matrix(system.mesh_vectors)
    dt_arr = np.atleast_1d(dt)
    a0, a1, a2, a3, a4, a5 = _coefficients(float(dt))
    lu = spla.splu(sp.csc_matrix(k + a0 * mm + a1 * c))
    dtr = d.toarray().T
    u = lu.solve(dtr)                                           # (n, M)
    du = d @ u
    dk, e = _tables(meshes, omega_m, dt_arr, np.atleast_1d(n_c))
    dk, e = dk[0], e[0]
    a, bv = output_stack(outputs, k.shape[0])
    nb = basis.rigid
    x = static_pinv(system, dtr @ e.mean(axis=0), nb)
    v = np.zeros_like(x)
    lum = spla.splu(sp.csc_matrix(mm))
    acc = lum.solve(dtr @ e[0] - k @ x - dtr @ (dk[0] * (d @ x)))
    nm = d.shape[0]
    steps = n_periods * int(n_c)
    n_rec = record_periods * int(n_c)
    start = steps - n_rec
    qs = np.zeros((n_rec, k.shape[0]))
    vs = np.zeros_like(qs)
    t_rec = np.zeros(n_rec)
    eye = np.eye(nm)
    period = int(n_c)
    watch, buf = _watched(n_periods, (1, period, nm))
    for step in range(1, steps + 1):
        j = step % int(n_c)
        rhs = dtr @ e[j] + mm @ (a0 * x + a2 * v + a3 * acc) + c @ (a1 * x + a4 * v + a5 * acc)
        z = lu.solve(rhs)
        coef = np.linalg.solve(eye + dk[j][:, None] * du, dk[j] * (d @ z))
        x_new = z - u @ coef
        acc_new = a0 * (x_new - x) - a2 * v - a3 * acc
        v = v + dt * ((1.0 - GAMMA) * acc + GAMMA * acc_new)
        x, acc = x_new, acc_new
        p, i_p = divmod(step - 1, period)
        if p in watch:
            buf[p][0, i_p] = d @ x
        if step > start:
            i = step - start - 1
            qs[i], vs[i], t_rec[i] = x, v, step * dt
    if nb.shape[1]:
        # remove the (round-off) rigid drift: M-orthogonal projection, as in every solver
        mn = mm @ nb
        g = np.linalg.solve(nb.T @ mn, mn.T @ qs.T)
        qs = qs - (nb @ g).T
        vs = vs - (nb @ np.linalg.solve(nb.T @ mn, mn.T @ vs.T)).T
    dte_t = qs @ dtr
    out_t = np.asarray((a @ qs.T).T + (bv @ vs.T).T)
    return t_rec[None], dte_t[None], out_t[None], _period_changes(buf, n_periods)
