"""Harmonic balance reduced to the mesh deflections (default solver, docs/solvers.md §2).

With two-sided lattice coefficients q(t) = Σ_k X_k e^{i ω_k t},
ω_k = 2π (Σ_m k_m fe_m + Σ_s j_s f_s) (mesh orders k_m, shaft orders j_s of the shafts whose
rotation orders appear in an excitation, :mod:`pipeline.dynamics.lattice`), the balance of
the equation of docs/equations.md §1 reads

    Z(ω_k) X_k + Σ_m D_mᵀ Σ_o g_{m,o} y_m(k − o) = Σ_m e_m(k) D_mᵀ ,  y_m(k) = D_m X_k,

Z(ω) = K̄ − ω²M + iωC(Ω), g_{m,o} the two-sided lines of δk_m at the lattice offsets
o = n e_m + j e_s(m) (line i of a signal over P mesh periods at i = nP + j,
:mod:`pipeline.dynamics.placement`; j = 0 without shaft orders), e_m the lines of k_m δ_s,m
placed the same way. Each parametric term is rank one, so with the mesh receptances
H(ω) = D Z(ω)⁻¹ Dᵀ (n_mesh × n_mesh) the balance collapses to (I + H T) y = H f on the lattice
(T the Toeplitz coupling of the δk lines, f the excitation lines), and the outputs follow from
Y_k = (A + iω_k B) Z(ω_k)⁻¹ Dᵀ (f_k − (T y)_k).

Rows and lattice dimensions: the sums above run over mesh *rows* r (one per single-point mesh,
one per slice of a mesh distributed over the face width), each with its own D_r, δk_r, δ_s,r,
and the lattice has one dimension per mesh frequency. Row r lives on dimension d(r)
(``MeshExcitation.dimension``, default the identity): its coupling lines g_{r,o} shift along
the offsets o = n e_{d(r)} + j e_{s(d(r))} of its mesh dimension (and that mesh's shaft
dimension, if any), its forcing sits at those offsets, and the unknowns are y_{k,r} = D_r X_k
for every
row, so a mesh of S slices contributes the rank-S parametric term Σ_s δk_s(t) D_sᵀ D_s.
The unknown (k, r) sits at index k·R + r (R rows).

Receptances come either from the modal basis of the mean system (``reduction="modal"``:
diagonal modal damping or the projected damping + gyroscopic matrices, plus the static residual
K̄⁺Dᵀ − Σ_kept φ_j b_jᵀ/ω_j²) or from sparse direct solves of Z(ω) (``reduction="direct"``,
for strong gyroscopic coupling; :class:`~pipeline.dynamics.options.SolverOptions`). At ω = 0
(the mean, and commensurate lattice points summing to 0 Hz) Z is singular because of the rigid
kinematic mode; K̄⁺ (M-orthogonal to it, docs/solvers.md §2.4) is used.

Convergence controls (defaults of :class:`~pipeline.dynamics.options.SolverOptions`, the same
for every solver): ``harmonics`` N = 6 per mesh (docs/solvers.md §2.3: N = 6 matches
14 to 6–7 digits with 3 stiffness/STE lines); the box lattice |k_m| ≤ N; the modal basis as built
by :func:`pipeline.dynamics.model.modal_reduction` (all modes, residual correction on). Lines of the
excitation above N are truncated. Check with
:func:`pipeline.dynamics.convergence.check_convergence`.

This module solves the reduced system; its parts live beside it: T, f and s on the lattice in
:mod:`pipeline.dynamics.reduced_problem`, H and the output receptances in
:mod:`pipeline.dynamics.receptances`, the lines of the :class:`~pipeline.dynamics.result.Response`
in :mod:`pipeline.dynamics.result` (shared with the Newmark and spectral solvers).
"""


from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .lattice import as_speed_mesh, mesh_frequency_ratios
from .model import (
    MeshExcitation,
    ModalReduction,
    OutputOperator,
    modal_reduction,
    row_dimensions,
    static_pinv,
)
from .options import DEFAULT_OPTIONS, SolverOptions
from .receptances import receptance_chunks
from .reduced_problem import ReducedProblem, apply_coupling, reduced_problem
from .result import Response, SolverTrouble, assemble_response, static_offset
from .stability import mark_unstable

__all__ = ["concatenate_chunks", "prepare", "solve_harmonic_balance", "solve_reduced"]


def _real_coupling(prob: ReducedProblem):
    """Speed-independent pieces of the real reduction (see :func:`solve_reduced`): T Q on the
    rows of the half lattice, Q on those rows, and the index sets."""
    p, nm = prob.lattice.size, prob.n_row
    n = p * nm
    c = p // 2
    zero = np.arange(c * nm, (c + 1) * nm)
    pos = np.arange((c + 1) * nm, n)
    neg = (p - 1 - pos // nm) * nm + pos % nm
    rows = np.concatenate([zero, pos])
    q = np.zeros((n, n), complex)                  # y = Q z, z = (y_0, Re y_+, Im y_+)
    q[zero, np.arange(nm)] = 1.0
    k = pos.size
    q[pos, nm + np.arange(k)] = 1.0
    q[pos, nm + k + np.arange(k)] = 1j
    q[neg, nm + np.arange(k)] = 1.0
    q[neg, nm + k + np.arange(k)] = -1j
    tq = np.asarray((sp.csr_matrix(q).T @ sp.csr_matrix(prob.coupling[rows]).T).T.toarray())
    return dict(c=c, zero=zero, pos=pos, neg=neg, rows=rows, q_rows=q[rows],
                tq=tq.reshape(p - c, nm, n))


def _sparse_pattern(prob: ReducedProblem):
    """COO pattern of I + blockdiag(H) T: for each nonzero T[(p, b), col] and each mesh m an
    entry ((p, m), col) of value H[p, m, b] T[(p, b), col], plus the identity."""
    t = sp.coo_matrix(prob.coupling)
    nm = prob.n_row
    n = prob.lattice.size * nm
    pt, bt = t.row // nm, t.row % nm
    rows = np.concatenate([pt * nm + m for m in range(nm)] + [np.arange(n)])
    cols = np.concatenate([t.col] * nm + [np.arange(n)])
    return dict(pt=pt, bt=bt, val=t.data, rows=rows, cols=cols)


def _solve_sparse(prob: ReducedProblem, h: np.ndarray) -> np.ndarray:
    ns, p, nm, _ = h.shape
    n = p * nm
    pat = prob.__dict__.get("_sparse")
    if pat is None:
        pat = _sparse_pattern(prob)
        object.__setattr__(prob, "_sparse", pat)
    pt, bt = pat["pt"], pat["bt"]
    data = np.concatenate([h[:, pt, m, bt] * pat["val"] for m in range(nm)]
                          + [np.ones((ns, n))], axis=1)
    hf = np.einsum("spab,pb->spa", h, prob.forcing.reshape(p, nm)).reshape(ns, n)
    y = np.empty((ns, n), complex)
    bad = []
    for i in range(ns):
        a = sp.csc_matrix((data[i], (pat["rows"], pat["cols"])), shape=(n, n))
        try:
            y[i] = spla.splu(a).solve(hf[i])
        except RuntimeError:
            bad.append(i)
    if bad:
        raise SolverTrouble(f"reduced harmonic-balance matrix singular at speed index(es) {bad}")
    return y


def solve_reduced(prob: ReducedProblem, h: np.ndarray, dense_limit: int = 160) -> np.ndarray:
    """Solve (I + blockdiag(H) T) y = blockdiag(H) f for every speed, y (n_s, P·M) [m].

    The lattice coefficients obey y_{−k} = conj(y_k), so the complex system is reduced to a
    real one of size P·M on z = (y_0, Re y_k, Im y_k) for the half lattice k > 0
    (lexicographic), y = Q z: the rows of the half lattice of (Q + blockdiag(H) T Q) z = H f,
    real and imaginary parts (the imaginary part of the k = 0 rows vanishes identically); about
    4× fewer operations than the complex LU. Raises SolverTrouble naming the speed indices
    where the reduced matrix is singular or the result is not finite.

    Above ``dense_limit`` unknowns (two or more meshes) the matrix is sparse (T holds a few
    Toeplitz bands along each mesh axis of the lattice): one sparse LU (SuperLU, COLAMD) per
    speed instead, several times cheaper than the dense real LU.
    """
    ns, p, nm, _ = h.shape
    n = p * nm
    if n > dense_limit:
        y = _solve_sparse(prob, h)
        if not np.all(np.isfinite(y)):
            bad = np.flatnonzero(~np.all(np.isfinite(y), axis=1)).tolist()
            raise SolverTrouble(f"reduced harmonic balance gave non-finite values at speed "
                                f"index(es) {bad}")
        return y
    rc = prob.__dict__.get("_real")
    if rc is None:
        rc = _real_coupling(prob)
        object.__setattr__(prob, "_real", rc)
    c, zero, pos, neg, rows = rc["c"], rc["zero"], rc["pos"], rc["neg"], rc["rows"]
    hr = h[:, c:]                                                    # (n_s, P−c, M, M)
    hf = np.einsum("spab,pb->spa", hr, prob.forcing.reshape(p, nm)[c:]).reshape(ns, -1)
    tq = rc["tq"]
    ar = np.empty((ns, p - c, nm, n), complex)
    for i in range(nm):                                              # M ≤ a few: tiny loop
        ar[:, :, i] = sum(hr[:, :, i, j, None] * tq[None, :, j] for j in range(nm))
    ar = ar.reshape(ns, rows.size, n) + rc["q_rows"][None]
    real = np.concatenate([ar.real, ar[:, nm:].imag], axis=1)
    rhs = np.concatenate([hf.real, hf[:, nm:].imag], axis=1)
    try:
        z = np.linalg.solve(real, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:
        bad = []
        for i in range(ns):
            try:
                np.linalg.solve(real[i], rhs[i])
            except np.linalg.LinAlgError:
                bad.append(i)
        raise SolverTrouble(f"reduced harmonic-balance matrix singular at speed index(es) "
                            f"{bad}") from None
    if not np.all(np.isfinite(z)):
        bad = np.flatnonzero(~np.all(np.isfinite(z), axis=1)).tolist()
        raise SolverTrouble(f"reduced harmonic balance gave non-finite values at speed "
                            f"index(es) {bad}")
    y = np.empty((ns, n), complex)
    k = pos.size
    y[:, zero] = z[:, :nm]
    y[:, pos] = z[:, nm:nm + k] + 1j * z[:, nm + k:]
    y[:, neg] = np.conj(y[:, pos])
    return y


def _check_meshes(system, meshes: Sequence[MeshExcitation]) -> None:
    d = sp.csr_matrix(system.mesh_vectors)
    if len(meshes) != d.shape[0]:
        raise ValueError(f"{len(meshes)} mesh excitation(s) for {d.shape[0]} mesh(es)")
    kbar = np.asarray(system.mesh_stiffness, float)
    for i, me in enumerate(meshes):
        row = d[i].toarray().ravel()
        if me.vector.shape != row.shape or not np.allclose(me.vector, row, rtol=1e-9,
                                                           atol=1e-12 * np.abs(row).max()):
            raise ValueError(f"mesh {i} ({me.name}): vector differs from system.mesh_vectors")
        if abs(me.mean_stiffness - kbar[i]) > 1e-9 * kbar[i]:
            raise ValueError(f"mesh {i} ({me.name}): K_0 = {me.mean_stiffness:.6g} N/m differs "
                             f"from the mean stiffness in K̄, {kbar[i]:.6g} N/m")


def prepare(system, meshes: Sequence[MeshExcitation], mesh_frequencies,
            options: SolverOptions, basis: ModalReduction | None):
    """Checks and speed-independent set-up shared by the lattice solvers: returns
    (fe (n_speed, n_dimension) [Hz], ReducedProblem, basis, K̄⁺Dᵀ or None) for the
    ``harmonics``, ``shaft_harmonics`` and ``reduction`` of ``options``."""
    dims = row_dimensions(meshes)
    fe = as_speed_mesh(mesh_frequencies, int(dims.max()) + 1 if dims.size else 0)
    _check_meshes(system, meshes)
    ratios = mesh_frequency_ratios(fe)
    prob = reduced_problem(meshes, ratios, options.harmonics, options.shaft_harmonics)
    if options.reduction == "modal" and basis is None:
        basis = modal_reduction(system)
    static = None
    if options.reduction == "direct":
        static = static_pinv(system, sp.csr_matrix(system.mesh_vectors).toarray().T,
                             basis.rigid if basis is not None else None)
    return fe, prob, basis, static


def solve_harmonic_balance(
    system,
    meshes: Sequence[MeshExcitation],
    mesh_frequencies: np.ndarray,
    outputs: Sequence[OutputOperator] = (),
    options: SolverOptions = DEFAULT_OPTIONS,
    basis: ModalReduction | None = None,
    *,
    shaft_speeds: Mapping[str, np.ndarray] | None = None,
    static_load: np.ndarray | None = None,
    stability: str = "monodromy",
    on_unstable: str = "nan",
) -> Response:
    """Steady-state periodic response by the reduced harmonic balance (docs/solvers.md §2).

    Parameters
    ----------
    system : :class:`~pipeline.dynamics.model.LinearSystem` or ``pipeline.fem.SystemMatrices``
    meshes : one :class:`MeshExcitation` per row of ``system.mesh_vectors`` (several rows of
        one lattice dimension for a mesh distributed over the face width)
    mesh_frequencies : fe_d [Hz] of each lattice dimension, shape (n_speed, n_dimension) (or
        (n_dimension,) for one speed, or (n_speed,) for one mesh); ratios fe_d/fe_0 must be
        the same at every speed
    outputs : :class:`OutputOperator` list (displacements, bearing loads, …)
    options : :class:`~pipeline.dynamics.options.SolverOptions`; read here: ``harmonics`` N
        (|k_m| ≤ N per mesh), ``shaft_harmonics`` J (shaft orders |j_s| ≤ J kept around every
        mesh line for excitations with ``mesh_periods`` > 1: pitch errors, runout, sidebands
        n·fe_m + j·f_s; None: every shaft order the excitation carries within |n| ≤ N; 0:
        none, the plain mesh lattice, lines at fractional mesh orders left out),
        ``reduction`` ("modal": modal receptances plus the static residual; "direct": sparse
        solves of Z(ω), physical C(Ω)) and ``gyroscopic``
    basis : modal reduction (reduction "modal"); None builds :func:`modal_reduction` with all
        modes
    shaft_speeds : Ω_s [rad/s] per shaft name, each (n_speed,), for the gyroscopic terms
    static_load : applied load F (n_dof,) [N, N·m]; adds Δ = K̄⁺(F − Σ W_m D_mᵀ) to the 0 Hz
        line of the outputs (docs/equations.md §2; the mean bearing loads then balance F)
    stability : "monodromy" (default: Magnus Floquet monodromy of the reduced modal system at
        every speed, :func:`pipeline.dynamics.stability.check_stability`), "screen"
        (first-order screen, DOP853 Floquet at flagged speeds; misses higher-order tongues),
        "floquet" (DOP853 at every speed) or "none"
    on_unstable : "nan" (amplitudes at unstable speeds set to NaN), "raise" or "keep"

    Returns
    -------
    :class:`Response`; unstable speeds have ``stable`` False and a reason; the margin per
    speed is ``stability_margin``.
    """
    fe, prob, basis, static = prepare(system, meshes, mesh_frequencies, options, basis)
    shaft_speeds = options.spin(shaft_speeds)
    reduction = options.reduction
    label = f"harmonic_balance/{reduction}"
    diagnostics = {"lattice_points": prob.lattice.size,
                   "collisions": len(prob.groups.collisions()),
                   "shaft_dimensions": prob.lattice.n_shaft}
    offset = static_offset(system, meshes, static_load, outputs,
                           basis.rigid if basis is not None else None)
    # each chunk of speeds is summed into its lines at once (as in the spectral iteration):
    # the output coefficients at every lattice point, (n_s, P, R) complex (~30 MB per speed
    # for 8 meshes at N = 1 and 22 bearings), are never held for more than one chunk
    parts = []
    for sl, h, out_fn in receptance_chunks(system, prob, fe, outputs, reduction, basis,
                                           shaft_speeds, static):
        y = solve_reduced(prob, h)
        g = out_fn(prob.forcing[None] - apply_coupling(prob, y))
        parts.append(assemble_response(prob, y, g, fe[sl], outputs, label, offset, diagnostics,
                                       meshes))
    resp = concatenate_chunks(parts, diagnostics)
    if stability == "none":
        return resp
    return mark_unstable(resp, system, meshes, basis, mode=stability, on_unstable=on_unstable,
                         shaft_speeds=shaft_speeds)


def concatenate_chunks(parts: Sequence[Response], diagnostics: dict) -> Response:
    """One :class:`Response` of the responses of consecutive speed chunks of one lattice
    (equal lines, outputs and method): every per-speed array joined along the speed axis
    (axis 0), ``diagnostics`` those of the whole call."""
    if not parts:
        raise ValueError("no speed chunks to join (no speeds)")
    return dataclasses.replace(
        parts[0], frequencies=np.concatenate([p.frequencies for p in parts]),
        mesh_frequencies=np.concatenate([p.mesh_frequencies for p in parts]),
        dte=np.concatenate([p.dte for p in parts]),
        mesh_force=np.concatenate([p.mesh_force for p in parts]),
        outputs={k: np.concatenate([p.outputs[k] for p in parts]) for k in parts[0].outputs},
        stable=np.concatenate([np.asarray(p.stable) for p in parts]),
        stability_reason=tuple(r for p in parts for r in p.stability_reason),
        diagnostics=diagnostics)
