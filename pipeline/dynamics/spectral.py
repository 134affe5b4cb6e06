"""Spectral iterative method (Perret-Liaudet 1996, JSV 196(2), 165–177; docs/solvers.md §5).

On the same reduced equations as the harmonic balance, (I + H T) y = H f, the Neumann (Born)
series y⁽⁰⁾ = H f, y⁽ᵖ⁺¹⁾ = H f − H T y⁽ᵖ⁾ converges iff the spectral radius of H T is < 1. A
radius ≥ 1 is not an instability (the direct solve stays valid), so speeds where the
iteration diverges or stalls fall back to the direct reduced solve and are reported.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from .harmonic_balance import concatenate_chunks, prepare, solve_reduced
from .model import MeshExcitation, ModalReduction, OutputOperator
from .options import DEFAULT_OPTIONS, SolverOptions
from .receptances import receptance_chunks
from .reduced_problem import apply_coupling
from .result import Response, assemble_response, static_offset
from .stability import mark_unstable

__all__ = ["neumann_iteration", "solve_spectral"]


def neumann_iteration(h: np.ndarray, coupling, forcing: np.ndarray,
                      tol: float = 1e-12, max_iter: int = 200):
    """Neumann series on the reduced lattice equations for every speed.

    h : mesh receptances (n_s, P, M, M) [m/N]; coupling : T (P·M × P·M), sparse or dense [N/m];
    forcing : f (P·M,) [N]; tol : relative change ‖Δy‖/‖y‖ to stop [1]
    Returns (y (n_s, P·M), converged (n_s,) bool, iterations (n_s,), radius estimate (n_s,)
    from the ratio of the last two increments).
    """
    ns, p, nm, _ = h.shape

    def apply_h(x):
        return np.einsum("spab,spb->spa", h, x.reshape(ns, p, nm)).reshape(ns, p * nm)

    y0 = apply_h(np.broadcast_to(forcing, (ns, p * nm)))
    y = y0.copy()
    converged = np.zeros(ns, bool)
    iters = np.zeros(ns, int)
    radius = np.zeros(ns)
    prev = np.full(ns, np.inf)
    active = np.ones(ns, bool)
    for it in range(1, max_iter + 1):
        y_new = y0 - apply_h(np.asarray((coupling @ y.T).T))
        inc = np.linalg.norm(y_new - y, axis=1)
        size = np.maximum(np.linalg.norm(y_new, axis=1), 1e-300)
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(np.isfinite(prev) & (prev > 0), inc / prev, 0.0)
        radius = np.where(active, ratio, radius)
        y = np.where(active[:, None], y_new, y)
        iters = np.where(active, it, iters)
        done = active & (inc <= tol * size)
        converged |= done
        diverging = active & (it > 5) & (ratio >= 1.0)
        active &= ~(done | diverging | ~np.isfinite(inc))
        prev = inc
        if not active.any():
            break
    return y, converged, iters, radius


def solve_spectral(
    system,
    meshes: Sequence[MeshExcitation],
    mesh_frequencies: np.ndarray,
    outputs: Sequence[OutputOperator] = (),
    options: SolverOptions = DEFAULT_OPTIONS,
    basis: ModalReduction | None = None,
    *,
    shaft_speeds: Mapping[str, np.ndarray] | None = None,
    static_load: np.ndarray | None = None,
    max_iter: int = 200,
    stability: str = "monodromy",
    on_unstable: str = "nan",
) -> Response:
    """Response by the spectral iteration, with the direct reduced solve as fallback.

    Parameters as :func:`~pipeline.dynamics.harmonic_balance.solve_harmonic_balance`, with
    ``options.tolerance`` the relative increment that stops the iteration [1], plus
    max_iter : iterations before falling back.
    ``diagnostics``: ``converged``, ``fell_back`` (speeds solved directly), ``iterations``,
    ``radius_estimate`` (ratio of successive increments ≈ spectral radius of H T).
    """
    fe, prob, basis, static = prepare(system, meshes, mesh_frequencies, options, basis)
    shaft_speeds = options.spin(shaft_speeds)
    reduction = options.reduction
    label = f"spectral/{reduction}"
    # each chunk of speeds is summed into its lines at once: the output coefficients at every
    # lattice point (n_s, P, R) are never held for more than one chunk
    offset = static_offset(system, meshes, static_load, outputs,
                           basis.rigid if basis is not None else None)
    parts, conv, its, rad, back = [], [], [], [], []
    for sl, h, out_fn in receptance_chunks(system, prob, fe, outputs, reduction, basis,
                                           shaft_speeds, static):
        y, c, it, r = neumann_iteration(h, prob.coupling, prob.forcing, options.tolerance,
                                        max_iter)
        fb = ~c
        if fb.any():
            y[fb] = solve_reduced(prob, h[fb])
        g = out_fn(prob.forcing[None] - apply_coupling(prob, y))
        parts.append(assemble_response(prob, y, g, fe[sl], outputs, label, offset, {}, meshes))
        conv.append(c)
        its.append(it)
        rad.append(r)
        back.append(fb)
    diag = {"converged": np.concatenate(conv), "fell_back": np.concatenate(back),
            "iterations": np.concatenate(its), "radius_estimate": np.concatenate(rad)}
    resp = concatenate_chunks(parts, diag)
    if stability == "none":
        return resp
    return mark_unstable(resp, system, meshes, basis, mode=stability, on_unstable=on_unstable,
                         shaft_speeds=shaft_speeds)
