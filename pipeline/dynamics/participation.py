"""Modal participation of a steady-state response line: which mode makes a line large
(docs/report.md §3).

At one line of angular frequency ω > 0 the harmonic balance (docs/solvers.md §2,
:mod:`pipeline.dynamics.harmonic_balance`) gives the displacement lines X of the mean system
loaded at its mesh rows,

    Z(ω) X = Dᵀ g,   Z(ω) = K̄ − ω²M + iωC(Ω),   g = f − (T y)   (one entry per mesh row),

f the excitation lines k δ_s and T y the parametric coupling of the DTE lines y = D X. Since
the total dynamic mesh-force line of row r is F_r = (k̄_r + iω c_r) y_r + (T y)_r − f_r
(:class:`pipeline.dynamics.result.Response`, ``mesh_force``), the generalised row force follows
from the solver's own output lines (:func:`generalized_mesh_force`):

    g_r = (k̄_r + iω c_r) y_r − F_r   [N].

On the modal basis of the mean system with the static residual (docs/solvers.md §3,
:class:`pipeline.dynamics.model.ModalReduction`) the same lines are

    X = Φ η + R g,   η = (Λ − ω² I + iω C_m(Ω))⁻¹ Φᵀ Dᵀ g,   R = K̄⁺Dᵀ − Σ_j φ_j b_jᵀ / ω_j²,

C_m(Ω) = Φᵀ C Φ + Σ_s Ω_s Φᵀ G_s Φ (:func:`pipeline.dynamics.receptances.modal_damping`). An
output y = A q + B q̇ (bearing loads: A = K_B T, B = C_B T) at the line is then the exact sum

    Y = Σ_j (A + iωB) φ_j η_j  +  (A + iωB) R g,

the contribution c_j of mode j plus the residual part of the truncated modes. With gyroscopic
terms, or a projected damping that is not diagonal, C_m is not diagonal: η_j is then the
coordinate of mode j in the *coupled* solve, the modes are not independent oscillators, and
the decomposition stays exact (it is the same linear solve, split by columns of Φ). The share
of mode j in the line is its component in phase with the line,

    s_j = Re(c_j Ȳ) / |Y|²   [1],   Σ_j s_j + s_residual = 1,

signed (a mode may cancel part of a line); the dominant mode is the one of largest s_j.
:attr:`LineParticipation.closure` is Y_solver − Σ_j c_j − residual: round-off for the modal
reduction, the modal truncation error for the ``direct`` reduction or another solver.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .model import ModalReduction

__all__ = ["LineParticipation", "generalized_mesh_force", "line_participation"]


@dataclass(frozen=True, eq=False)
class LineParticipation:
    """Modal decomposition of output lines at one frequency (module docstring).

    omega : ω [rad/s] of the line
    modal : η (m,) modal coordinates of the line [√kg·m …]
    contributions : c_j (n_out, m) [output units], mode j's part of each output line
    residual : (n_out,) [output units], the static-residual part (A + iωB) R g
    line : (n_out,) [output units], the solver's output lines Y the decomposition is checked
        against
    """

    omega: float
    modal: np.ndarray
    contributions: np.ndarray
    residual: np.ndarray
    line: np.ndarray

    @property
    def closure(self) -> np.ndarray:
        """Y − Σ_j c_j − residual (n_out,) [output units]."""
        return self.line - self.contributions.sum(axis=1) - self.residual

    def shares(self) -> np.ndarray:
        """s_j = Re(c_j Ȳ)/|Y|² (n_out, m) [1] (NaN where Y = 0)."""
        y = self.line[:, None]
        power = np.abs(y) ** 2
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(power > 0, np.real(self.contributions * np.conj(y)) / power,
                            np.nan)

    def residual_share(self) -> np.ndarray:
        """s_residual = Re(residual Ȳ)/|Y|² (n_out,) [1]."""
        power = np.abs(self.line) ** 2
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(power > 0, np.real(self.residual * np.conj(self.line)) / power,
                            np.nan)

    def dominant(self) -> np.ndarray:
        """Index of the mode of largest share for every output line (n_out,) (−1 without
        modes)."""
        if self.contributions.shape[1] == 0:
            return np.full(self.line.shape, -1)
        return np.argmax(np.nan_to_num(self.shares(), nan=-np.inf), axis=1)


def generalized_mesh_force(mean_stiffness: np.ndarray, mesh_damping: np.ndarray, omega: float,
                           dte: np.ndarray, mesh_force: np.ndarray) -> np.ndarray:
    """g_r = (k̄_r + iω c_r) y_r − F_r (n_row,) [N] of one dynamic line (ω > 0, module
    docstring): ``mean_stiffness`` k̄_r [N/m], ``mesh_damping`` c_r [N·s/m], ``dte`` y_r [m] and
    ``mesh_force`` F_r [N] the line's DTE and total mesh force of every mesh row."""
    if not omega > 0:
        raise ValueError(f"the generalised mesh force is taken at a dynamic line, ω = {omega}")
    k = np.asarray(mean_stiffness, float)
    c = np.asarray(mesh_damping, float)
    return (k + 1j * omega * c) * np.asarray(dte, complex) - np.asarray(mesh_force, complex)


def line_participation(basis: ModalReduction, a, b, omega: float, g: np.ndarray,
                       cm: np.ndarray | None, line: np.ndarray) -> LineParticipation:
    """Modal participation of the output lines ``line`` (n_out,) at ω = ``omega`` [rad/s]
    (module docstring).

    Parameters
    ----------
    basis : the modal reduction the response was solved on (modes, b = Φᵀ Dᵀ, residual R)
    a, b : displacement and velocity parts of the outputs (n_out × n_dof), dense or sparse
        (:func:`pipeline.dynamics.model.output_stack`); ``b`` may be None
    g : generalised mesh-row force of the line (n_row,) [N] (:func:`generalized_mesh_force`)
    cm : C_m(Ω) (m × m) [1/s] (:func:`pipeline.dynamics.receptances.modal_damping`), None for
        the diagonal 2ζ_jω_j
    line : the solver's output lines Y (n_out,) the decomposition is checked against
    """
    a = sp.csr_matrix(a)
    op = a if b is None else a + 1j * omega * sp.csr_matrix(b)
    g = np.asarray(g, complex)
    lam = basis.omega**2
    force = basis.mesh_modal @ g                                     # Φᵀ Dᵀ g  (m,)
    if cm is None:
        eta = force / (lam - omega**2 + 2j * basis.damping_ratios * basis.omega * omega)
    else:
        eta = np.linalg.solve(np.diag(lam - omega**2) + 1j * omega * np.asarray(cm), force)
    shapes_out = np.asarray(op @ basis.shapes)                       # (A + iωB) Φ
    contributions = shapes_out * eta[None, :]
    residual = np.asarray(op @ (basis.residual @ g)).ravel()
    return LineParticipation(float(omega), eta, contributions, residual,
                             np.asarray(line, complex).ravel())
