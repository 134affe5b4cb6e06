"""Modes of the mean system (mean mesh stiffness, no speed): K̄ φ = ω² M φ.

docs/modes.md §1, docs/solvers.md §3: the modal basis of the response stage is the
set of modes of K̄ = K_s + Σ_m k̄_m D_mᵀ D_m (the mesh is stiff: never the modes of the
structure without it), mass-normalised (φᵀ M φ = 1, φᵀ K̄ φ = ω²).

Method
------
1. The zero-energy motions (the rigid kinematic mode of each torsionally free train, and any
   other zero mode of the supports) are the null space N of K̄
   (:func:`pipeline.fem.static.null_space`). Their number is checked against what the supports
   allow (:func:`pipeline.fem.static.expected_rigid_modes`): an unexpected one raises
   :class:`pipeline.fem.static.SingularSupportError` (or, on request, is kept apart and
   reported with a warning). They are M-orthonormalised and set apart (``rigid_shapes``).
2. Elastic modes: dense ``scipy.linalg.eigh(K̄, M)`` for small models; otherwise the sparse
   Lanczos shift-invert ``scipy.sparse.linalg.eigsh(K̄, M, sigma=−s)`` on the factorised
   K̄ + s M (positive definite for s > 0 even with the rigid modes present; Ericsson & Ruhe
   1980). Eigenvectors falling in the rigid subspace are discarded (their number must equal
   dim N); every kept pair is M-orthogonalised against N and its residual
   ‖K̄φ − ω²Mφ‖ / ‖K̄φ‖ checked; if it exceeds 1e-3 × the accepted value (a dense solution
   with very light nodes), two steps of block inverse iteration with Rayleigh–Ritz refine
   the kept modes before the final check.
3. A non-symmetric K̄ (cross-coupled bearing stiffness) is replaced by its symmetric part
   with a RuntimeWarning (the projected Campbell diagram adds the skew part back).
4. Selection: all elastic modes with f ≤ ``frequency_limit`` [Hz], at most ``count`` modes.
   With a limit the sparse solve grows its block until a mode above the limit is found.

Numerical trouble (no convergence, large residuals, a rigid-mode count that disagrees with the
null space) raises :class:`ModalError`; nothing is returned silently.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from pipeline.fem.assembly import SystemMatrices
from pipeline.fem.model import DriveTrain
from pipeline.fem.static import expected_rigid_modes, rigid_modes, zero_energy_motions

TWO_PI = 2.0 * np.pi


class ModalError(RuntimeError):
    """The eigen-solution failed (no convergence, large residual, inconsistent rigid modes)."""


@dataclass(frozen=True, eq=False)
class ModalBasis:
    """Mass-normalised modes of the mean system.

    Attributes
    ----------
    frequencies : (n_modes,) natural frequencies f_j [Hz], ascending
    angular : (n_modes,) ω_j = 2π f_j [rad/s]
    shapes : (n_dof, n_modes) φ_j, φᵀ M φ = I, φᵀ K̄ φ = diag(ω²) [m/√kg, rad/√(kg·m²) …]
    rigid_shapes : (n_dof, n_rigid) M-orthonormal basis of the zero-frequency motions
    rigid_report : which DoFs/shafts take part in the zero-frequency motions (text)
    expected_rigid : number of zero modes the supports allow
    frequency_limit : limit used [Hz] (None: none)
    count : maximum number of modes asked (None: none)
    method : "dense" or "sparse"
    residual : largest relative residual ‖K̄φ − ω²Mφ‖ / ‖K̄φ‖ of the kept modes [1]
    complete : True if ``shapes`` holds every elastic mode of the model
    """

    frequencies: np.ndarray
    angular: np.ndarray
    shapes: np.ndarray
    rigid_shapes: np.ndarray
    rigid_report: str
    expected_rigid: int
    frequency_limit: float | None
    count: int | None
    method: str
    residual: float
    complete: bool

    @property
    def n_modes(self) -> int:
        return int(self.frequencies.size)

    @property
    def eigenvalues(self) -> np.ndarray:
        """ω_j² [rad²/s²]."""
        return self.angular**2


def _mass_orthonormal(x: np.ndarray, m: sp.spmatrix) -> np.ndarray:
    """M-orthonormal basis of span(x) (x n × r of full rank) by the eigen-decomposition of xᵀMx."""
    if x.shape[1] == 0:
        return x
    g = x.T @ (m @ x)
    w, u = np.linalg.eigh(0.5 * (g + g.T))
    if w.min() <= 1e-14 * max(w.max(), 1e-300):
        raise ModalError("a zero-energy motion carries no mass (massless rigid DoFs)")
    return x @ (u / np.sqrt(w))


def _m_project_out(phi: np.ndarray, rigid_m: np.ndarray, m: sp.spmatrix) -> np.ndarray:
    """φ − R Rᵀ M φ for an M-orthonormal R."""
    if rigid_m.shape[1] == 0:
        return phi
    return phi - rigid_m @ (rigid_m.T @ (m @ phi))


def _normalise(phi: np.ndarray, m: sp.spmatrix) -> np.ndarray:
    """Scale columns to φᵀMφ = 1, sign fixed by the largest component (positive)."""
    mass = np.einsum("ij,ij->j", phi, m @ phi)
    phi = phi / np.sqrt(mass)
    big = np.argmax(np.abs(phi), axis=0)
    sign = np.sign(phi[big, np.arange(phi.shape[1])])
    sign[sign == 0] = 1.0
    return phi * sign


def _rigid_fraction(phi: np.ndarray, rigid_m: np.ndarray, m: sp.spmatrix) -> np.ndarray:
    """Share of each (M-normalised) column's mass norm in the rigid subspace [1]."""
    if rigid_m.shape[1] == 0:
        return np.zeros(phi.shape[1])
    mass = np.einsum("ij,ij->j", phi, m @ phi)
    c = rigid_m.T @ (m @ phi)
    return np.sum(c**2, axis=0) / mass


def _shift(k: sp.spmatrix, m: sp.spmatrix) -> float:
    """Negative-side shift s [rad²/s²]: 1e-6 × the mean diagonal ratio K̄_ii/M_ii (scale only)."""
    kd, md = np.abs(k.diagonal()), np.abs(m.diagonal())
    ok = md > 0
    ratio = np.median(kd[ok] / md[ok]) if ok.any() else 1.0
    return float(max(ratio * 1e-6, 1e-300))


def _dense_pairs(k: sp.spmatrix, m: sp.spmatrix) -> tuple[np.ndarray, np.ndarray]:
    try:
        lam, vec = sla.eigh(k.toarray(), m.toarray())
    except np.linalg.LinAlgError as exc:  # M not positive definite
        raise ModalError(f"dense eigen-solution failed: {exc} (is the mass matrix positive "
                         "definite? every DoF needs mass or inertia)") from exc
    return lam, vec


def _sparse_pairs(k: sp.spmatrix, m: sp.spmatrix, n_pairs: int,
                  tol: float) -> tuple[np.ndarray, np.ndarray]:
    s = _shift(k, m)
    lu = spla.splu(sp.csc_matrix(k + s * m))
    op = spla.LinearOperator(k.shape, matvec=lu.solve, dtype=float)
    try:
        lam, vec = spla.eigsh(k, k=n_pairs, M=m, sigma=-s, which="LM", OPinv=op, tol=tol)
    except spla.ArpackNoConvergence as exc:
        raise ModalError(f"sparse eigen-solution did not converge: {len(exc.eigenvalues)} of "
                         f"{n_pairs} eigenpairs converged") from exc
    order = np.argsort(lam)
    return lam[order], vec[:, order]


def _residuals(k, m, phi) -> tuple[np.ndarray, np.ndarray]:
    """(Rayleigh quotients φᵀK̄φ of M-normalised φ, relative residuals ‖K̄φ − ω²Mφ‖/‖K̄φ‖)."""
    kphi = k @ phi
    omega2 = np.einsum("ij,ij->j", phi, kphi)
    res = (np.linalg.norm(kphi - (m @ phi) * omega2, axis=0)
           / np.maximum(np.linalg.norm(kphi, axis=0), 1e-300))
    return omega2, res


def _refine(k, m, phi, rigid, steps: int = 2) -> np.ndarray:
    """Block inverse iteration on (K̄ + sM) with Rayleigh–Ritz (Bathe 1996 §11.6): improves
    eigenvectors of an ill-conditioned M (light nodes) from the dense solver. ``phi`` must
    hold the lowest elastic modes (then the subspace converges to them)."""
    lu = spla.splu(sp.csc_matrix(k + _shift(k, m) * m))
    for _ in range(steps):
        x = _m_project_out(lu.solve(m @ phi), rigid, m)
        kr, mr = x.T @ (k @ x), x.T @ (m @ x)
        _, u = sla.eigh(0.5 * (kr + kr.T), 0.5 * (mr + mr.T))
        phi = _normalise(x @ u, m)
    return phi


def rigid_basis(matrices: SystemMatrices, model: DriveTrain | None = None,
                expected: int | None = None, allow_extra: bool = False,
                dense_limit: int = 600) -> tuple[np.ndarray, int, str]:
    """Zero-frequency motions of K̄ (:func:`pipeline.fem.static.rigid_modes`, the count
    checked there), M-orthonormalised, with their report.

    Parameters
    ----------
    matrices : assembled model
    model : drive train, to count the rigid modes its supports allow and name them by shaft
    expected : allowed number (None: from ``model``, or 1 without one)
    allow_extra : keep more zero modes than allowed (warn) instead of raising
    dense_limit : null-space detection size limit for the dense path (see ``null_space``)

    Returns
    -------
    (rigid shapes (n_dof × r), expected count, report text)

    Raises
    ------
    SingularSupportError if the count differs from ``expected`` (fewer, always; more, unless
    ``allow_extra``).
    """
    if expected is None:
        expected = 1 if model is None else expected_rigid_modes(model)
    basis = rigid_modes(matrices.stiffness, expected, matrices.dofs, dense_limit=dense_limit,
                        model=model, allow_extra=allow_extra)
    report = (f"{basis.shape[1]} zero-frequency mode(s) (supports allow {expected}): "
              f"{zero_energy_motions(basis, matrices.dofs, model)}")
    return _mass_orthonormal(basis, matrices.mass), int(expected), report


def band_top(harmonics: int, mesh_frequency_per_rpm, top_speed_rpm: float,
             max_frequency: float | None = None) -> float:
    """Top of the modal band [Hz]: ``max_frequency`` when given, else 2 H max_m(fe_m/N) N_top.

    The default is twice the highest mesh-harmonic line H fe of the speed range, fe_m/N from
    :func:`pipeline.fem.static.mesh_frequency_per_rpm`: a modal basis reaching it truncates
    the response at H harmonics with the modes above it entering only through the static
    residual. The basis stage solves the modes and fits ``damping.modal_ratio`` up to it (sweep
    top quantised, :func:`pipeline.study.slices.damping_band`), the modes stage keeps the modes
    up to it (sweep top speed) and the response stage those up to it (its block's top speed).

    Parameters
    ----------
    harmonics : H, highest mesh harmonic of the response (``solver.harmonics``) [1]
    mesh_frequency_per_rpm : fe_m / N of every mesh [Hz/rpm]
    top_speed_rpm : N_top, highest input speed [rpm]
    max_frequency : explicit band top (``modal.max_frequency``) [Hz]; None: the default
    """
    if max_frequency is not None:
        return float(max_frequency)
    return float(2.0 * harmonics * np.max(mesh_frequency_per_rpm) * top_speed_rpm)


def mean_modes(
    matrices: SystemMatrices,
    frequency_limit: float | None = None,
    count: int | None = None,
    model: DriveTrain | None = None,
    expected_rigid: int | None = None,
    allow_extra_rigid: bool = False,
    dense_limit: int = 800,
    tol: float = 1e-10,
    max_residual: float = 1e-6,
) -> ModalBasis:
    """Elastic modes of the mean system (K̄, M) up to ``frequency_limit`` and/or ``count``.

    Parameters
    ----------
    matrices : assembled model (M, K̄ with the mean mesh stiffnesses)
    frequency_limit : keep modes with f ≤ limit [Hz] (None: no limit)
    count : keep at most this many elastic modes (None: no limit; the dense path then
        returns every mode, the sparse path needs a limit or a count)
    model : drive train (rigid-mode count and report in shaft terms)
    expected_rigid : number of zero modes allowed (None: from ``model``, 1 without)
    allow_extra_rigid : keep unexpected zero modes apart with a warning instead of raising
    dense_limit : models with at most this many DoFs use dense ``eigh``
    tol : ARPACK relative tolerance [1]
    max_residual : largest accepted relative residual ‖K̄φ − ω²Mφ‖/‖K̄φ‖ [1]

    Raises
    ------
    ModalError (non-convergence, residuals, rigid-subspace inconsistency),
    SingularSupportError (unexpected zero modes), ValueError (bad arguments).
    """
    if count is not None and count < 1:
        raise ValueError("count must be ≥ 1")
    k = sp.csr_matrix(matrices.stiffness)
    m = sp.csr_matrix(matrices.mass)
    n = k.shape[0]
    skew = spla.norm(k - k.T) if k.nnz else 0.0
    if skew > 1e-12 * max(spla.norm(k), 1e-300):
        warnings.warn(f"K̄ is not symmetric (‖K̄ − K̄ᵀ‖/‖K̄‖ = {skew / spla.norm(k):.1e}, "
                      "cross-coupled bearings): the mean-system modes use its symmetric part; "
                      "the Campbell diagram keeps the full matrix", RuntimeWarning, stacklevel=2)
        k = sp.csr_matrix(0.5 * (k + k.T))
    rigid, expected, report = rigid_basis(matrices, model, expected_rigid, allow_extra_rigid)
    r = rigid.shape[1]
    n_elastic = n - r
    if n <= dense_limit:
        lam, vec = _dense_pairs(k, m)
        method, complete_solve = "dense", True
    else:
        if frequency_limit is None and count is None:
            raise ValueError("the sparse path needs a frequency_limit or a count")
        n_pairs = r + (count if count is not None else 20)
        while True:
            n_pairs = min(n_pairs, n - 1)
            lam, vec = _sparse_pairs(k, m, n_pairs, tol)
            top = np.sqrt(max(lam[-1], 0.0)) / TWO_PI
            enough_count = count is not None and n_pairs - r >= count
            enough_limit = frequency_limit is not None and top > frequency_limit
            if enough_count or enough_limit or n_pairs >= n - 1:
                break
            n_pairs *= 2
        method, complete_solve = "sparse", n_pairs >= n_elastic + r
    frac = _rigid_fraction(vec, rigid, m)
    is_rigid = frac > 0.5
    if int(is_rigid.sum()) != r:
        raise ModalError(f"the eigen-solution holds {int(is_rigid.sum())} rigid-like vectors "
                         f"but the null space of K̄ has dimension {r}")
    lam, vec, frac = lam[~is_rigid], vec[:, ~is_rigid], frac[~is_rigid]
    if np.any(frac > 1e-6):
        raise ModalError(f"elastic modes overlap the rigid subspace (M-share up to "
                         f"{frac.max():.2e})")
    if lam.size and lam.min() <= 0:
        raise ModalError(f"non-positive eigenvalue {lam.min():.3e} outside the null space "
                         "(unexpected zero-frequency mode)")
    freq = np.sqrt(lam) / TWO_PI
    keep = np.ones(lam.size, dtype=bool)
    if frequency_limit is not None:
        keep &= freq <= frequency_limit
    idx = np.flatnonzero(keep)
    if count is not None:
        idx = idx[:count]
    phi = _normalise(_m_project_out(vec[:, idx], rigid, m), m)
    omega2, res = _residuals(k, m, phi)
    if res.size and res.max() > 1e-3 * max_residual:
        phi = _refine(k, m, phi, rigid)
        omega2, res = _residuals(k, m, phi)
    worst = float(res.max()) if res.size else 0.0
    if worst > max_residual:
        raise ModalError(f"eigenpair residual {worst:.2e} exceeds {max_residual:.1e}")
    omega = np.sqrt(omega2)
    complete = complete_solve and idx.size == n_elastic
    return ModalBasis(
        frequencies=omega / TWO_PI, angular=omega, shapes=phi, rigid_shapes=rigid,
        rigid_report=report, expected_rigid=expected, frequency_limit=frequency_limit,
        count=count, method=method, residual=worst, complete=bool(complete),
    )
