"""The result of the periodic-response solvers: line spectra of a solved lattice.

:class:`Response` holds one-sided complex peak line amplitudes (docs/conventions.md §2) at every
speed: the dynamic transmission error D_r q [m] and the total mesh force
F_r(t) = W_r + k_r(t)(D_r q − δ_s,r(t)) + c_r D_r q̇ [N] of every mesh row (docs/equations.md
§8), and the lines of every output operator (bearing loads [N, N·m], displacements [m, rad]),
with the stability verdict and margin per speed (docs/solvers.md §6). The solvers share the
steps from lattice coefficients to a :class:`Response`: lattice points of equal physical
frequency are summed into one line exactly once (:func:`assemble_response`, docs/solvers.md
§2.1), the static deflection Δ = K̄⁺(F − Σ W_r D_rᵀ) of the applied load adds its outputs to
the 0 Hz line (:func:`static_offset`, docs/equations.md §2), and the stability check marks
unstable speeds (:func:`finish_response`). :class:`SolverTrouble` names the speeds where a
solve fails numerically.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from .lattice import LineGroups
from .model import (
    MeshExcitation,
    ModalReduction,
    OutputOperator,
    mesh_damping_force,
    output_stack,
    static_pinv,
)
from .reduced_problem import ReducedProblem, apply_coupling
from .stability import mark_unstable

__all__ = ["Response", "SolverTrouble", "assemble_response", "finish_response",
           "line_response", "static_offset"]


class SolverTrouble(RuntimeError):
    """Numerical trouble (singular reduced system, non-convergence) at given speed points."""


@dataclass(frozen=True, eq=False)
class Response:
    """Steady-state periodic response as line spectra (docs/conventions.md §2).

    x(t) = Re Σ_l X_l e^{i 2π f_l t}, one-sided complex peak amplitudes, 0 Hz line = mean,
    t = 0 at pinion angle 0.

    frequencies : f_l (n_speed, n_line) [Hz]
    mesh_orders : representative mesh orders (n_line, n_mesh) [1], one column per mesh
        dimension (f_l = Σ_m mesh_orders_m fe_m + Σ_s shaft_orders_s f_s)
    line_members : per line, every lattice point summed into it (k_i, n_mesh + n_shaft) [1]
        (mesh orders, then shaft orders)
    mesh_frequencies : fe_m (n_speed, n_mesh) [Hz], one per mesh dimension
    dte : dynamic transmission error D_r q of every mesh row (n_speed, n_row, n_line) [m]
        (one row per mesh, or per slice of a distributed mesh)
    mesh_force : total dynamic mesh force of every row along the STE direction
        F_r(t) = W_r + k_r(t)(D_r q − δ_s,r(t)) + c_r D_r q̇ (n_speed, n_row, n_line) [N]
        (elastic and viscous parts of the tooth force); its mean is W_r in the quasi-static
        limit (positive = compression); sum the rows of a mesh for its force
    outputs : name → (n_speed, n_row, n_line) complex line amplitudes of each output operator
    stable : (n_speed,) bool, False where the system is parametrically unstable (amplitudes
        there are NaN unless the caller asked to keep them); all True when not checked
    stability_reason : per speed, why it was flagged ("" when stable)
    method : solver used; harmonics : N
    diagnostics : solver-specific figures (iterations, fallbacks, steps, ...)
    shaft_orders : representative shaft orders j_s of each line (n_line, n_shaft) [1]
    shafts : names of the shaft dimensions (n_shaft,); shaft_harmonics : J
    stability_margin : (n_speed,) largest Floquet growth rate max Re(s)/(2π fe_1) [1] of the
        free vibrations (> 0: unstable; see :mod:`pipeline.dynamics.monodromy`); NaN where not
        computed, None when no stability check ran
    """

    frequencies: np.ndarray
    mesh_orders: np.ndarray
    line_members: tuple[np.ndarray, ...]
    mesh_frequencies: np.ndarray
    dte: np.ndarray
    mesh_force: np.ndarray
    outputs: dict[str, np.ndarray]
    stable: np.ndarray
    stability_reason: tuple[str, ...]
    method: str
    harmonics: int
    diagnostics: dict = field(default_factory=dict)
    shaft_orders: np.ndarray | None = None
    shafts: tuple[str, ...] = ()
    shaft_harmonics: int = 0

    stability_margin: np.ndarray | None = None

    def __post_init__(self):
        if self.shaft_orders is None:
            object.__setattr__(self, "shaft_orders",
                               np.zeros((self.mesh_orders.shape[0], 0), int))

    @property
    def n_line(self) -> int:
        return self.mesh_orders.shape[0]

    def line(self, orders, shaft_orders=None) -> int:
        """Index of the line holding the lattice point of mesh orders ``orders`` (an int for one
        mesh; or all D orders) and shaft orders ``shaft_orders`` (default 0)."""
        k = np.atleast_1d(np.asarray(orders, int))
        d = self.mesh_orders.shape[1] + self.shaft_orders.shape[1]
        if k.size < d:
            j = np.zeros(d - k.size, int) if shaft_orders is None else np.atleast_1d(
                np.asarray(shaft_orders, int))
            k = np.concatenate([k, j])
        for i, mem in enumerate(self.line_members):
            if np.any(np.all(mem == k, axis=1)):
                return i
        raise KeyError(f"orders {k.tolist()} are not among the reported lines")


def _lines(groups: LineGroups, x: np.ndarray) -> np.ndarray:
    """Sum lattice-point two-sided coefficients (…, P) into one-sided lines (…, n_line)."""
    out = np.empty(x.shape[:-1] + (groups.n_line,), complex)
    for i, mem in enumerate(groups.members):
        v = x[..., mem].sum(axis=-1)
        out[..., i] = v.real if groups.relative_frequency[i] == 0 else 2.0 * v
    return out


def assemble_response(prob: ReducedProblem, y: np.ndarray, y_out: np.ndarray,
                      mesh_frequencies: np.ndarray, outputs: Sequence[OutputOperator],
                      method: str, offset: np.ndarray | None = None,
                      diagnostics: dict | None = None,
                      meshes: Sequence[MeshExcitation] = ()) -> Response:
    """Lines from the DTE lattice coefficients y (n_s, P·M) [m] and the output coefficients
    y_out (n_s, P, R) at every lattice point; ``offset`` (R,) adds a constant to the 0 Hz line;
    ``meshes`` give the mesh damping of the viscous mesh-force part (none when empty).
    """
    lat, groups = prob.lattice, prob.groups
    ns = y.shape[0]
    nm = prob.n_row
    yy = y.reshape(ns, lat.size, nm)
    rel = y - prob.ste[None]
    force = (prob.mean_stiffness[None, None] * rel.reshape(ns, lat.size, nm)
             + apply_coupling(prob, rel).reshape(ns, lat.size, nm))
    origin = lat.origin
    force[:, origin, :] += prob.loads[None]
    dte = _lines(groups, np.moveaxis(yy, 1, 2))
    mf = _lines(groups, np.moveaxis(force, 1, 2))
    out_lines = _lines(groups, np.moveaxis(y_out, 1, 2))
    zero = int(np.flatnonzero(groups.relative_frequency == 0)[0])
    if offset is not None:
        out_lines[:, :, zero] += offset[None]
    res = {}
    r0 = 0
    for o in outputs:
        res[o.name] = out_lines[:, r0:r0 + o.n_rows]
        r0 += o.n_rows
    fe = np.atleast_2d(mesh_frequencies)
    freqs = fe[:, :1] * groups.relative_frequency[None]
    mf = mf + mesh_damping_force(meshes, freqs, dte)
    return line_response(prob, freqs, fe, dte, mf, res, method, diagnostics)


def line_response(prob: ReducedProblem, freqs, fe, dte, mf, outputs, method,
                  diagnostics) -> Response:
    """:class:`Response` of the lines of ``prob`` (orders and members from its groups)."""
    lat, groups = prob.lattice, prob.groups
    ns = freqs.shape[0]
    nm = lat.n_mesh
    return Response(freqs, groups.orders[:, :nm], tuple(lat.points[m] for m in groups.members),
                    fe, dte, mf, outputs, np.ones(ns, bool), ("",) * ns, method,
                    lat.harmonics, diagnostics or {}, groups.orders[:, nm:], lat.shafts,
                    lat.shaft_harmonics)


def static_offset(system, meshes, static_load, outputs, rigid) -> np.ndarray | None:
    """Outputs A δ (n_out,) [output units] of the static deflection δ = K̄⁺ (F − Dᵀ W)
    (:func:`static_pinv`, M-orthogonal to the rigid modes ``rigid``) under the static load
    F = ``static_load`` (n_dof,) [N, N·m] less the mean mesh loads W_m [N]
    (:meth:`MeshExcitation.load`): the offset of the 0 Hz line. None when ``static_load`` is
    None."""
    if static_load is None:
        return None
    d = sp.csr_matrix(system.mesh_vectors).toarray()
    w = np.array([me.load() for me in meshes])
    delta = static_pinv(system, np.asarray(static_load, float) - d.T @ w, rigid)
    a, _ = output_stack(outputs, d.shape[1])
    return a @ delta


def finish_response(system, meshes: Sequence[MeshExcitation], prob: ReducedProblem,
                    y: np.ndarray, y_out: np.ndarray, fe: np.ndarray,
                    outputs: Sequence[OutputOperator], label: str, diagnostics: dict,
                    basis: ModalReduction | None, static_load: np.ndarray | None, stability: str,
                    on_unstable: str, shaft_speeds) -> Response:
    """The lines of a solved lattice (:func:`assemble_response`) with the static offset of
    ``static_load`` on the 0 Hz line, then the stability check ``stability`` ("none",
    "monodromy", "screen" or "floquet", see
    :func:`pipeline.dynamics.harmonic_balance.solve_harmonic_balance`)."""
    rigid = basis.rigid if basis is not None else None
    offset = static_offset(system, meshes, static_load, outputs, rigid)
    resp = assemble_response(prob, y, y_out, fe, outputs, label, offset, diagnostics, meshes)
    if stability == "none":
        return resp
    return mark_unstable(resp, system, meshes, basis, mode=stability, on_unstable=on_unstable,
                         shaft_speeds=shaft_speeds)
