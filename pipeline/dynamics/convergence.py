"""Convergence checks of the harmonic balance (harmonics per mesh, modal truncation).

Defaults (:class:`~pipeline.dynamics.options.SolverOptions`, documented in
:mod:`pipeline.dynamics.harmonic_balance`): N = 6 harmonics per mesh on the box lattice
|k_m| ≤ N; all modes with the static residual correction. The user checks a
choice by :func:`check_convergence`: it solves again with N → ``factor``·N and, for the modal
method, with the direct method or a richer basis, and reports the largest relative line
difference per output over the lines both runs hold.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from .harmonic_balance import solve_harmonic_balance
from .model import MeshExcitation, ModalReduction, OutputOperator
from .options import DEFAULT_OPTIONS, SolverOptions
from .result import Response

__all__ = ["ConvergenceReport", "check_convergence", "compare_responses"]


@dataclass(frozen=True)
class ConvergenceReport:
    """Largest relative line differences [1] between a reference and a refined run.

    harmonics : max difference N vs factor·N relative to the largest line, per quantity
        ("dte", "mesh_force", outputs); see :func:`compare_responses`
    basis : max rel. difference modal basis vs ``reference`` (direct or richer basis), or {}
    tolerance : the acceptance threshold [1]; converged : all differences ≤ tolerance
    """

    harmonics: dict
    basis: dict
    tolerance: float
    converged: bool


def compare_responses(a: Response, b: Response) -> dict:
    """Max difference |X_a − X_b| relative to the largest line of ``b`` (per speed and row:
    max_l |X_b,l|), over the lines common to both (matched by orders), per quantity [1]."""
    idx_a, idx_b = [], []
    for i, mem in enumerate(a.line_members):
        try:
            j = b.line(mem[0])
        except KeyError:
            continue
        idx_a.append(i)
        idx_b.append(j)

    def rel(x, y):
        x, y = x[..., idx_a], y[..., idx_b]
        ok = np.isfinite(x) & np.isfinite(y)
        scale = np.nanmax(np.abs(y), axis=-1, keepdims=True, initial=0.0)
        scale = np.where(scale > 0, scale, 1.0)
        return float(np.max(np.where(ok, np.abs(x - y) / scale, 0.0), initial=0.0))

    out = {"dte": rel(a.dte, b.dte), "mesh_force": rel(a.mesh_force, b.mesh_force)}
    for k in a.outputs:
        out[k] = rel(a.outputs[k], b.outputs[k])
    return out


def check_convergence(system, meshes: Sequence[MeshExcitation], mesh_frequencies: np.ndarray,
                      outputs: Sequence[OutputOperator] = (),
                      options: SolverOptions = DEFAULT_OPTIONS,
                      basis: ModalReduction | None = None, factor: int = 2,
                      reference_basis: ModalReduction | str | None = "direct",
                      shaft_speeds: Mapping[str, np.ndarray] | None = None,
                      tolerance: float = 1e-3) -> ConvergenceReport:
    """Solve with the N = ``options.harmonics`` and ``factor``·N harmonics, and J and J + 2
    shaft orders when ``options.shaft_harmonics`` J is not None (and the basis against
    ``reference_basis``: "direct" sparse solves, another :class:`ModalReduction`, or None to
    skip) at the speeds ``mesh_frequencies`` [Hz]; relative tolerance ``tolerance`` [1]."""
    kw = dict(outputs=outputs, shaft_speeds=shaft_speeds, stability="none")
    j = options.shaft_harmonics
    base = solve_harmonic_balance(system, meshes, mesh_frequencies, options=options,
                                  basis=basis, **kw)
    finer = replace(options, harmonics=factor * options.harmonics,
                    shaft_harmonics=None if j is None else j + 2)
    fine = solve_harmonic_balance(system, meshes, mesh_frequencies, options=finer, basis=basis,
                                  **kw)
    dh = compare_responses(base, fine)
    db = {}
    if isinstance(reference_basis, str):
        ref = solve_harmonic_balance(system, meshes, mesh_frequencies,
                                     options=replace(options, reduction=reference_basis), **kw)
        db = compare_responses(base, ref)
    elif reference_basis is not None:
        ref = solve_harmonic_balance(system, meshes, mesh_frequencies, options=options,
                                     basis=reference_basis, **kw)
        db = compare_responses(base, ref)
    worst = max(list(dh.values()) + list(db.values()) + [0.0])
    return ConvergenceReport(dh, db, tolerance, bool(worst <= tolerance))
