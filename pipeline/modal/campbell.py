"""Campbell diagram, whirl, mesh-frequency lines and the critical-speed table.

Complex modes of M q̈ + (C + Σ_s Ω_s G_s) q̇ + K̄ q = 0 at each input speed, every shaft s
turning at its own speed Ω_s = ratio_s Ω_input (ratios from the kinematic mode,
:func:`pipeline.fem.static.shaft_speed_ratios`; docs/frames.md §4). Two solvers:

* ``"projected"`` (default): the mean-system basis Φ (mass-normalised, rigid modes excluded),
  η̈ + (ΦᵀCΦ + Σ_s Ω_s ΦᵀG_sΦ) η̇ + diag(ω²) η = 0 (docs/modes.md §4, docs/solvers.md §3), a
  dense 2m × 2m eigenproblem per speed. Exact up to truncation. Measured on the 300-DoF
  two-shaft model (0–30,000 rpm, Rayleigh damping), largest relative error on the tracks
  below 2 kHz: basis ≤ 5 kHz 2.4e-4 (ζ 6.3e-4), ≤ 10 kHz 1.7e-5, ≤ 20 kHz 1.5e-6. A basis
  reaching less than 2× the tracked range triggers a RuntimeWarning. The kinematic mode is
  left out: gyroscopic terms do not act on a pure spin; a torsional bearing damping would
  couple it (not modelled here).
* ``"full"``: the first-order form of the whole model, z = [q; q̇],
  ż = [[0, I], [−M⁻¹K̄, −M⁻¹C(Ω)]] z (dense; small models only).

An eigenvalue λ = −ζω_n + iω_d (Im λ > 0) gives the Campbell frequency f = ω_d/2π [Hz] and the
damping ratio ζ = −Re λ/|λ| [1]. Zero and real (overdamped) eigenvalues are left out and
counted.

Mode tracking: the modes at the first speed are ordered by frequency; from one speed to the
next they are paired by the modal assurance criterion MAC = |ψ_aᴴ M ψ_b|² /
((ψ_aᴴ M ψ_a)(ψ_bᴴ M ψ_b)) (Allemang & Brown 1982), maximised by an optimal assignment
(``scipy.optimize.linear_sum_assignment``), so tracks keep their identity through crossings.

Whirl: in each shaft's local frame (x = spin axis, :func:`pipeline.fem.frames.local_frame`) the
lateral components (v, w) of the translation and (θy, θz) of the tilt of every node of ψ
describe elliptical orbits of sense sign(Im(v w̄)) about +x and ellipticity
r = 2 Im(v w̄) / (|v|² + |w|²) ∈ [−1, 1] (±1 circular, 0 planar). Relative to the sense of the
shaft's spin sign(Ω_s), an orbit whirls forward (r > 0) or backward (r < 0) (Lalanne &
Ferraris 1998 ch. 2; Friswell et al. 2010 §3.5: a mode is forward or backward when all its
orbits are, mixed otherwise). Per mode, with the mass weights m_i of the diagonal of M:
the forward and backward shares are the lateral energy Σ m_i (|v|² + |w|²) of the orbits with
r > 1e-3 and r < −1e-3, and the index d = Σ m_i r_i (|v|² + |w|²) / Σ m_i (|v|² + |w|²).
Classes (:func:`whirl_class`): "none" below 10 % lateral kinetic energy (torsional/axial),
"forward" / "backward" when ≥ 90 % of the lateral energy whirls that way, "planar" when more
than half is in planar orbits (|r| ≤ 1e-3: no speed, or an isotropic pair at zero speed, whose
degenerate modes make the class at Ω = 0 arbitrary), otherwise "mixed".

Mesh-frequency lines: fe_m = z_driver,m |ratio_driver| N_input / 60 [Hz] for an input speed
N_input [rpm] (z_driver the tooth count of the driving gear of mesh m). A critical speed is
each crossing h fe_m(N) = f_j(N) inside the speed range, with the mode's mesh strain-energy
ratio ρ_j,m (complex-mode form k̄|Dψ|² / ψᴴK̄ψ, equal to docs/modes.md §2 for real shapes);
the table is ranked by ρ (docs/modes.md §2: the critical modes are the high-ρ ones).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.optimize import linear_sum_assignment

from pipeline.fem.assembly import SystemMatrices, sum_rows_by_mesh
from pipeline.fem.frames import local_frame
from pipeline.fem.model import DriveTrain
from pipeline.fem.static import mesh_frequency_per_rpm, shaft_speed_ratios

from .eigen import ModalBasis, ModalError
from .indicators import ModeIndicators, mesh_names

RPM = 2.0 * np.pi / 60.0  # rad/s per rpm
TWO_PI = 2.0 * np.pi


@dataclass(frozen=True, eq=False)
class ReducedModel:
    """Mean-system basis projection: ω² (m,), ΦᵀK̄Φ (m×m, diag(ω²) unless K̄ has a
    non-symmetric part) [1/s²], ΦᵀCΦ (m×m) [1/s], ΦᵀG_sΦ per shaft [1], DΦ (n_mesh × m)
    [m/√kg…], Φ (n_dof × m) and k̄ (n_mesh,) [N/m]."""

    omega2: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    gyroscopic: dict[str, np.ndarray]
    mesh_shapes: np.ndarray
    shapes: np.ndarray
    mesh_stiffness: np.ndarray


@dataclass(frozen=True, eq=False)
class Campbell:
    """Tracked complex modes over input speed.

    Attributes
    ----------
    speeds_rpm : (n_speed,) input-shaft speeds [rpm]
    ratios : shaft name → speed per unit input speed [1] (signed, about the shaft axis)
    frequencies : (n_speed, n_track) damped natural frequencies Im λ / 2π [Hz] (NaN: lost)
    damping_ratios : (n_speed, n_track) ζ = −Re λ / |λ| [1]
    whirl_index : (n_speed, n_track) d ∈ [−1, 1] (+1 forward, −1 backward circular)
    lateral_share : (n_speed, n_track) lateral (bending) kinetic-energy share [1]
    forward_share, backward_share : (n_speed, n_track) shares of the lateral energy in
        forward / backward orbits [1]
    mesh_ratio : (n_speed, n_track, n_mesh) ρ of the complex mode [1]
    mac : (n_speed, n_track) MAC with the same track at the previous speed (1 at the first)
    mean_mode : (n_speed, n_track) index of the mean-system mode with the largest share
    n_dropped : (n_speed,) eigenvalues left out (zero or overdamped); −1 where only the
        modes near the tracks were solved (:func:`near_modes`)
    method : "projected" or "full"
    mesh_names : mesh names (columns of ``mesh_ratio``)
    basis_modes : mean-system modes of the projection (-1: the full state space)
    note : why the tracks are not the requested ones ("" when they are): no oscillatory
        mode at the first speed (no tracks), or the tracking fell back to another selection
        (:func:`tracked_selection`, :func:`pipeline.modal.analysis.modal_analysis`)
    """

    speeds_rpm: np.ndarray
    ratios: dict[str, float]
    frequencies: np.ndarray
    damping_ratios: np.ndarray
    whirl_index: np.ndarray
    lateral_share: np.ndarray
    forward_share: np.ndarray
    backward_share: np.ndarray
    mesh_ratio: np.ndarray
    mac: np.ndarray
    mean_mode: np.ndarray
    n_dropped: np.ndarray
    method: str
    mesh_names: tuple[str, ...]
    basis_modes: int = -1
    note: str = ""

    @property
    def whirl(self) -> np.ndarray:
        """(n_speed, n_track) "forward", "backward", "mixed", "planar" or "none" (module doc)."""
        return whirl_class(self.forward_share, self.backward_share, self.lateral_share)


@dataclass(frozen=True)
class CriticalSpeed:
    """One crossing h·fe_m = f_j (input speed [rpm], frequency [Hz], ρ and ζ [1]).

    ``rho`` is the complex mode's ρ at the crossing speed, ``rho_mean`` that of the
    mean-system mode ``mean_mode`` (NaN without indicators); ``track`` indexes the Campbell
    tracks, ``whirl`` and ``label`` describe the mode."""

    input_speed_rpm: float
    frequency_hz: float
    track: int
    mean_mode: int
    mesh: str
    mesh_index: int
    harmonic: int
    rho: float
    damping_ratio: float
    whirl: str
    label: str
    rho_mean: float = float("nan")


def whirl_class(forward: np.ndarray, backward: np.ndarray, lateral: np.ndarray,
                lateral_min: float = 0.1, dominance: float = 0.9, planar: float = 0.5
                ) -> np.ndarray:
    """Whirl names from the forward and backward shares of the lateral energy and the lateral
    share of the kinetic energy (all [1]; see the module docstring)."""
    fw, bw = np.asarray(forward, float), np.asarray(backward, float)
    lateral = np.asarray(lateral, float)
    out = np.full(fw.shape, "mixed", dtype=object)
    out[fw + bw < planar] = "planar"
    out[fw >= dominance] = "forward"
    out[bw >= dominance] = "backward"
    out[~(lateral >= lateral_min)] = "none"
    return out


def speed_ratios(model: DriveTrain, basis: ModalBasis, input_node: int) -> dict[str, float]:
    """Shaft speed per unit input speed from the kinematic mode of ``basis`` (one rigid mode)."""
    return shaft_speed_ratios(model, basis.rigid_shapes, input_node)


def shaft_speeds(ratios: Mapping[str, float], input_speed_rpm: float) -> dict[str, float]:
    """Ω_s = ratio_s × N_input × 2π/60 [rad/s] for an input speed [rpm]."""
    return {name: float(r) * float(input_speed_rpm) * RPM for name, r in ratios.items()}


def project(basis: ModalBasis, matrices: SystemMatrices) -> ReducedModel:
    """Project C, G_s and D on the mean-system modes of ``basis`` (mass-normalised)."""
    phi = basis.shapes
    c = phi.T @ (matrices.damping @ phi)
    g = {name: phi.T @ (gs @ phi) for name, gs in matrices.gyroscopic.items()}
    k = sp.csr_matrix(matrices.stiffness)
    skew = 0.5 * (k - k.T)
    stiff = np.diag(basis.angular**2)
    if skew.nnz:
        stiff = stiff + phi.T @ (skew @ phi)
    return ReducedModel(omega2=basis.angular**2, stiffness=stiff, damping=c, gyroscopic=g,
                        mesh_shapes=np.asarray(matrices.mesh_vectors @ phi), shapes=phi,
                        mesh_stiffness=np.asarray(matrices.mesh_stiffness, float))


def truncate(reduced: ReducedModel, count: int) -> ReducedModel:
    """The projection on the ``count`` lowest modes of ``reduced``'s basis (its leading
    blocks: the projection is linear, so this equals :func:`project` on the truncated basis)."""
    k = slice(0, int(count))
    return ReducedModel(omega2=reduced.omega2[k], stiffness=reduced.stiffness[k, k],
                        damping=reduced.damping[k, k],
                        gyroscopic={n: g[k, k] for n, g in reduced.gyroscopic.items()},
                        mesh_shapes=reduced.mesh_shapes[:, k], shapes=reduced.shapes[:, k],
                        mesh_stiffness=reduced.mesh_stiffness)


def gyroscopic_shift(reduced: ReducedModel, omegas: Mapping[str, float]) -> np.ndarray:
    """Estimate of how far each mean-system mode's frequency moves at shaft speeds ``omegas``
    [rad/s]: (m,) [Hz].

    For every pair (j, k) of undamped modes coupled by g = |Σ_s Ω_s (ΦᵀG_sΦ)_jk|, the 2 × 2
    gyroscopic system λ² + ω_j² ± iλg … has ω⁴ − (ω_j² + ω_k² + g²) ω² + ω_j² ω_k² = 0 (exact
    for an isolated pair: ω_j ± g/2 for a degenerate one, g²ω_j/(2(ω_k² − ω_j²)) far apart);
    the estimate sums the moves of ω_j over every partner k. On the bull-gear benchmark rotor
    (benchmarks/bench_campbell.py, pinion at 36,000 rpm) it lies within 1.0–1.3 × the shift of
    every mode below 30 kHz solved with the complete basis.
    """
    w = np.sqrt(np.maximum(reduced.omega2, 0.0))
    g = np.zeros((w.size, w.size))
    for name, speed in omegas.items():
        if speed:
            g = g + speed * reduced.gyroscopic[name]
    total = w[:, None] ** 2 + w[None, :] ** 2 + np.abs(g) ** 2
    disc = np.sqrt(np.maximum(total**2 - 4.0 * (w[:, None] * w[None, :]) ** 2, 0.0))
    root = np.sqrt(np.where(w[:, None] >= w[None, :], total + disc, total - disc) / 2.0)
    move = np.abs(root - w[:, None])
    np.fill_diagonal(move, 0.0)
    return move.sum(axis=1) / TWO_PI


def frequency_bands(basis: ModalBasis, reduced: ReducedModel, omegas: Mapping[str, float],
                    safety: float = 2.0, margin: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    """(lowest, highest) Campbell frequency [Hz] each mean-system mode can reach up to the
    shaft speeds ``omegas`` [rad/s]: f_j √(1 − ζ_j²) − w_j and f_j + w_j, with
    w_j = ``safety`` × :func:`gyroscopic_shift` + ``margin`` × f_j and ζ_j = (ΦᵀCΦ)_jj / 2ω_j
    (the damped frequency of the diagonal term)."""
    f = basis.frequencies
    width = safety * gyroscopic_shift(reduced, omegas) + margin * f
    zeta = np.diag(reduced.damping) / np.maximum(2.0 * basis.angular, 1e-300)
    return f * np.sqrt(np.clip(1.0 - zeta**2, 0.0, 1.0)) - width, f + width


def tracked_modes(bands: tuple[np.ndarray, np.ndarray], mesh_ratio: np.ndarray,
                  mesh_frequency_per_rpm: np.ndarray, sweep_rpm: tuple[float, float],
                  harmonics: Sequence[int], threshold: float) -> np.ndarray:
    """Mean-system modes worth tracking: those whose frequency band (:func:`frequency_bands`)
    meets a mesh line h fe_m(N), N in ``sweep_rpm`` [rpm], h in ``harmonics``, of a mesh m in
    which they store a strain-energy ratio ρ_j,m ≥ ``threshold`` (docs/modes.md §2: below it a
    crossing hardly responds). Indices, increasing; when no mode qualifies, the crossable mode
    with the largest ρ (or, without any, the mode with the largest ρ), so that the diagram
    keeps one track (:func:`tracked_selection` also says which rule chose).

    Parameters
    ----------
    bands : (lowest, highest) Campbell frequency of each mode [Hz]
    mesh_ratio : (n_modes, n_mesh) ρ_j,m [1]
    mesh_frequency_per_rpm : (n_mesh,) fe_m / |N| [Hz/rpm]
    sweep_rpm : lowest and highest input speed of the sweep [rpm]
    harmonics : mesh harmonics h of the critical-speed table
    threshold : ρ threshold [1]
    """
    return tracked_selection(bands, mesh_ratio, mesh_frequency_per_rpm, sweep_rpm, harmonics,
                             threshold)[0]


def tracked_selection(bands: tuple[np.ndarray, np.ndarray], mesh_ratio: np.ndarray,
                      mesh_frequency_per_rpm: np.ndarray, sweep_rpm: tuple[float, float],
                      harmonics: Sequence[int], threshold: float) -> tuple[np.ndarray, str]:
    """:func:`tracked_modes` (same parameters) and a note: "" when some mode qualifies, else
    which fall-back chose the single track (no mode of ρ ≥ ``threshold`` a line can cross:
    e.g. a sweep far below the mesh mode)."""
    low, high = bands
    n_lo, n_hi = sorted(abs(float(v)) for v in sweep_rpm)
    per_rpm = np.asarray(mesh_frequency_per_rpm, float)
    crossable = np.zeros(mesh_ratio.shape, bool)
    for h in harmonics:
        crossable |= ((high[:, None] >= h * per_rpm[None, :] * n_lo)
                      & (low[:, None] <= h * per_rpm[None, :] * n_hi))
    chosen = np.flatnonzero(np.any(crossable & (mesh_ratio >= threshold), axis=1))
    if chosen.size:
        return chosen, ""
    score = np.where(crossable, mesh_ratio, -1.0).max(axis=1)
    any_crossable = bool(score.max() >= 0)
    best = int(np.argmax(score if any_crossable else mesh_ratio.max(axis=1)))
    rule = ("the crossable mode of largest ρ" if any_crossable else
            "no mode is crossable within the sweep: the mode of largest ρ (the mesh mode)")
    return np.array([best]), (
        f"no mode that a mesh line h·fe (h ≤ {max(harmonics)}) can cross within the sweep "
        f"{n_lo:.6g}–{n_hi:.6g} rpm has ρ ≥ {threshold:g}; tracked {rule}: mode {best} "
        f"({0.5 * (low[best] + high[best]):.6g} Hz, ρ = {float(mesh_ratio[best].max()):.3g})")


def _oscillatory(lam: np.ndarray) -> np.ndarray:
    """Mask of eigenvalues with Im λ > 0 that are neither zero nor overdamped."""
    scale = max(np.abs(lam).max(), 1e-300) if lam.size else 1.0
    return (lam.imag > 1e-9 * scale) & (np.abs(lam) > 1e-9 * scale)


def _state_modes(m_inv_k: np.ndarray, m_inv_c: np.ndarray, min_abs: float = 0.0
                 ) -> tuple[np.ndarray, np.ndarray, int]:
    """(λ, displacement shapes, n_dropped) of ż = [[0, I], [−M⁻¹K, −M⁻¹C]] z, Im λ > 0 and
    |λ| > ``min_abs`` [1/s]; n_dropped counts the state eigenvalues not represented (real
    ones, and both members of each dropped pair)."""
    n = m_inv_k.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-m_inv_k, -m_inv_c]])
    lam, vec = sla.eig(a, check_finite=False)
    if not np.all(np.isfinite(lam)):
        raise ModalError("state-space eigen-solution returned non-finite eigenvalues")
    keep = _oscillatory(lam) & (np.abs(lam) > min_abs)
    n_dropped = int(lam.size - 2 * keep.sum())
    lam, vec = lam[keep], vec[:n, keep]
    order = np.argsort(lam.imag)
    return lam[order], vec[:, order], n_dropped


def projected_modes(reduced: ReducedModel, omegas: Mapping[str, float]
                    ) -> tuple[np.ndarray, np.ndarray, int]:
    """Complex modes in modal coordinates at shaft speeds ``omegas`` [rad/s]:
    (λ (k,) [1/s], η (m × k), n_dropped)."""
    c = reduced.damping.copy()
    for name, w in omegas.items():
        if w:
            c = c + w * reduced.gyroscopic[name]
    return _state_modes(reduced.stiffness, c)


def diagonal_stiffness(reduced: ReducedModel) -> bool:
    """True when ΦᵀK̄Φ = diag(ω²) to round-off (1e-12 × ω²_max): K̄ has no skew part."""
    return bool(np.allclose(reduced.stiffness, np.diag(reduced.omega2), rtol=0.0,
                            atol=1e-12 * float(reduced.omega2.max())))


def near_modes(reduced: ReducedModel, omegas: Mapping[str, float], shifts: Sequence[complex],
               starts: np.ndarray, powers: int = 3, max_powers: int = 12,
               tol: float = 1e-9) -> tuple[np.ndarray, np.ndarray, float]:
    """The complex modes of the projected model near each shift, without the whole spectrum:
    (λ (k,) [1/s], η (m × k), largest relative residual of the tracked pairs [1]), Im λ > 0,
    increasing Im λ.

    In the scaled first-order form z = [Ω̃η; η̇] (Ω̃ = diag ω, nearly normal for light
    damping), A = [[0, Ω̃], [−Ω̃, −C̃]] with C̃ = ΦᵀCΦ + Σ_s Ω_s ΦᵀG_sΦ (K̃ = Ω̃² when K̄ is
    symmetric). Shifts within 10 % of each other form a group g of mean shift σ_g; for the
    starts Z_g = [Ω̃η_j; σ_j η_j] of its members, the block Krylov vectors Z_g, S_g Z_g, …,
    S_g^p Z_g of the shift-inverted S_g = (A − σ_gI)⁻¹ (block inverse iteration, Bathe 1996
    §11.2) span, together, the subspace on which A is solved by Rayleigh–Ritz (Saad 2011
    §4.3); (A − σI)⁻¹ comes from one LU of the m × m matrix
    P = Ω̃ + σ(C̃ + σI)Ω̃⁻¹: x₁ = −P⁻¹(b₂ + (C̃ + σI)Ω̃⁻¹b₁), x₂ = Ω̃⁻¹(b₁ + σx₁). The powers
    grow (up to ``max_powers``) until the Ritz pair nearest each shift has the relative
    residual ‖Az − λz‖ / (|λ|‖z‖) ≤ ``tol``; the residual reached is returned (the caller
    solves the whole spectrum when it stays above ``tol``)."""
    if not diagonal_stiffness(reduced):
        raise ValueError("near_modes needs K̃ = diag(ω²) (a symmetric K̄)")
    c = reduced.damping.copy()
    for name, w in omegas.items():
        if w:
            c = c + w * reduced.gyroscopic[name]
    w = np.sqrt(reduced.omega2)
    m = w.size
    shifts = np.asarray(shifts, dtype=complex)

    def a_times(z):  # A z = [Ω̃ z₂; −Ω̃ z₁ − C̃ z₂]
        return np.vstack([w[:, None] * z[m:], -w[:, None] * z[:m] - c @ z[m:]])

    # shifts within 10 % of each other share one factorisation (a block of start vectors)
    order = np.argsort(np.abs(shifts))
    groups = [[int(order[0])]]
    for j in order[1:]:
        if abs(shifts[j]) > 1.1 * abs(shifts[groups[-1][0]]):
            groups.append([])
        groups[-1].append(int(j))
    factors, blocks = [], []
    for members in groups:
        sigma = complex(np.mean(shifts[members]))
        cs = c + sigma * np.eye(m)
        factors.append((sigma, cs, sla.lu_factor(np.diag(w) + sigma * cs / w[None, :],
                                                 check_finite=False)))
        z = np.vstack([w[:, None] * starts[:, members], sigma * starts[:, members]])
        blocks.append([z.astype(complex) / np.linalg.norm(z, axis=0)])

    def apply(g, x):
        sigma, cs, lu = factors[g]
        x1 = -sla.lu_solve(lu, x[m:] + cs @ (x[:m] / w[:, None]), check_finite=False)
        return np.vstack([x1, (x[:m] + sigma * x1) / w[:, None]])

    residual = np.inf
    for depth in range(1, max_powers + 1):
        for g in range(len(groups)):
            x = apply(g, blocks[g][-1])
            blocks[g].append(x / np.linalg.norm(x, axis=0))
        if depth < powers:
            continue
        q, _ = np.linalg.qr(np.hstack([v for blk in blocks for v in blk]))
        aq = a_times(q)
        theta, y = sla.eig(q.conj().T @ aq, check_finite=False)
        z = q @ y
        res = (np.linalg.norm(aq @ y - z * theta, axis=0)
               / np.maximum(np.abs(theta) * np.linalg.norm(z, axis=0), 1e-300))
        nearest = [int(np.argmin(np.abs(theta - sigma))) for sigma in shifts]
        residual = float(res[nearest].max())
        if residual <= tol:
            break
    keep = _oscillatory(theta) & (res <= max(1e3 * tol, residual))
    theta, z = theta[keep], z[:, keep]
    order = np.argsort(theta.imag)
    return theta[order], z[:m, order] / w[:, None], residual


def full_modes(matrices: SystemMatrices, omegas: Mapping[str, float], max_dof: int = 2000,
               min_frequency: float = 0.0) -> tuple[np.ndarray, np.ndarray, int]:
    """Complex modes of the whole model (dense first-order form) at shaft speeds ``omegas``
    [rad/s]: (λ (k,) [1/s], ψ (n_dof × k), n_dropped). Modes with |λ|/2π below
    ``min_frequency`` [Hz] (the kinematic mode and its rounding noise) are dropped. Small
    models only (O(n³)): more than ``max_dof`` DoFs raise ``ValueError``."""
    if matrices.mass.shape[0] > max_dof:
        raise ValueError(f"full state space limited to {max_dof} DoFs "
                         f"({matrices.mass.shape[0]} given): use method='projected'")
    m = matrices.mass.toarray()
    try:
        chol = sla.cho_factor(m)
    except np.linalg.LinAlgError as exc:
        raise ModalError("the mass matrix is not positive definite") from exc
    c = matrices.damping_at(dict(omegas)).toarray()
    return _state_modes(sla.cho_solve(chol, matrices.stiffness.toarray()), sla.cho_solve(chol, c),
                        TWO_PI * min_frequency)


def mac_matrix(a: np.ndarray, b: np.ndarray, weight: sp.spmatrix | None = None) -> np.ndarray:
    """MAC_ij = |a_iᴴ W b_j|² / ((a_iᴴ W a_i)(b_jᴴ W b_j)) of shape columns (W = I if None)."""
    wb = b if weight is None else weight @ b
    wa = a if weight is None else weight @ a
    num = np.abs(a.conj().T @ wb) ** 2
    na = np.real(np.einsum("ij,ij->j", a.conj(), wa))
    nb = np.real(np.einsum("ij,ij->j", b.conj(), wb))
    return num / np.maximum(np.outer(na, nb), 1e-300)


def _whirl(psi: np.ndarray, matrices: SystemMatrices, model: DriveTrain,
           ratios: Mapping[str, float], sense: float, planar: float = 1e-3
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(whirl index d, lateral kinetic share, forward share, backward share) of displacement
    shapes ψ (n_dof × k); orbits with |ellipticity| ≤ ``planar`` count as planar."""
    nn = len(model.nodes)
    diag = np.asarray(matrices.mass.diagonal(), float).reshape(nn, 6)
    wt, wr = diag[:, :3].mean(axis=1), diag[:, 3:].mean(axis=1)
    p = psi.reshape(nn, 6, -1)
    total = np.einsum("n,nik->k", wt, np.abs(p[:, :3]) ** 2) + np.einsum(
        "n,nik->k", wr, np.abs(p[:, 3:]) ** 2)
    lat = np.zeros(psi.shape[1])
    num = np.zeros(psi.shape[1])
    fwd = np.zeros(psi.shape[1])
    bwd = np.zeros(psi.shape[1])
    shaft_of = np.array([n.shaft for n in model.nodes], dtype=object)
    for s in model.shafts:
        idx = np.flatnonzero(shaft_of == s.name)
        if idx.size == 0:
            continue
        r = local_frame(s.axis)
        sign = np.sign(ratios.get(s.name, 0.0) * sense)
        for off, w in ((0, wt[idx]), (3, wr[idx])):
            loc = np.einsum("ij,njk->nik", r, p[idx, off:off + 3])
            v, x = loc[:, 1], loc[:, 2]
            e = w[:, None] * (np.abs(v) ** 2 + np.abs(x) ** 2)
            orbit = sign * w[:, None] * 2.0 * np.imag(v * np.conj(x))
            ell = orbit / np.maximum(e, 1e-300)
            lat += e.sum(axis=0)
            num += orbit.sum(axis=0)
            fwd += np.sum(e * (ell > planar), axis=0)
            bwd += np.sum(e * (ell < -planar), axis=0)
    norm = np.maximum(lat, 1e-300)
    return num / norm, lat / np.maximum(total, 1e-300), fwd / norm, bwd / norm


def _complex_rho(dpsi: np.ndarray, strain: np.ndarray, kbar: np.ndarray) -> np.ndarray:
    """(k, n_mesh) k̄_m |D_m ψ|² / ψᴴK̄ψ."""
    return (kbar[:, None] * np.abs(dpsi) ** 2 / np.maximum(strain, 1e-300)).T


#: the projected Campbell basis of tracked modes reaches at least this multiple of their
#: highest frequency (the rule of the RuntimeWarning below) …
BASIS_FACTOR = 2.0

#: … and further, until the estimated truncation error of every tracked eigenvalue
#: (:func:`truncation_error`) is at most this [1]
TRUNCATION_TOL = 1e-5

#: relative residual ‖Az − λz‖/(|λ|‖z‖) of the tracked modes solved by :func:`near_modes`
#: (their eigenvalue error, A being nearly normal: far below TRUNCATION_TOL)
NEAR_TOL = 1e-9


def truncation_error(reduced: ReducedModel, modes: np.ndarray,
                     omegas_list: Sequence[Mapping[str, float]]) -> np.ndarray:
    """Estimated relative eigenvalue error of each mode in ``modes`` when the projected model
    keeps only its first n modes: (len(modes), m + 1) [1], column n for the basis of n modes.

    Eliminating the left-out modes F from λ²η + λC̃η + Ω̃²η = 0 adds −λ² C̃_jF Q_FF(λ)⁻¹ C̃_Fj
    to mode j's equation (Q_FF = λ²I + λC̃_FF + Ω̃_F²); with Q_FF diagonal, λ = iω_j and
    δλ = −δQ/Q'(λ) ≈ −δQ/2λ, the relative error is estimated by
    ½ Σ_{k∈F} |C̃_jk C̃_kj| / |ω_k² − ω_j² + iω_j C̃_kk| (second-order perturbation; Meirovitch
    1980 §4.10), the largest over the shaft speeds ``omegas_list`` [rad/s]: an estimate, not a
    bound (within 30 % of the error measured in tests/modal/test_tracking.py). A left-out mode
    near ω_j makes it large, as it should.
    """
    w2 = reduced.omega2
    w = np.sqrt(w2)
    worst = np.zeros((modes.size, w.size + 1))
    for omegas in omegas_list:
        c = reduced.damping.copy()
        for name, speed in omegas.items():
            if speed:
                c = c + speed * reduced.gyroscopic[name]
        cj = c[modes]
        wj = w[modes][:, None]
        term = (0.5 * np.abs(cj * c[:, modes].T)
                / np.maximum(np.abs(w2[None, :] - wj**2 + 1j * wj * np.diag(c)[None, :]),
                             1e-300))
        term[np.arange(modes.size), modes] = 0.0
        tail = np.concatenate([np.cumsum(term[:, ::-1], axis=1)[:, ::-1],
                               np.zeros((modes.size, 1))], axis=1)
        worst = np.maximum(worst, tail)
    return worst


def campbell_basis_size(basis: ModalBasis, reduced: ReducedModel, modes: np.ndarray,
                        top: float, omegas_list: Sequence[Mapping[str, float]]) -> int:
    """Number of basis modes of the projected Campbell diagram of ``modes``: those up to
    :data:`BASIS_FACTOR` × ``top`` [Hz] and more until :func:`truncation_error` ≤
    :data:`TRUNCATION_TOL` (at most the whole basis)."""
    least = max(int(np.sum(basis.frequencies <= BASIS_FACTOR * top)), int(modes.max()) + 1)
    error = truncation_error(reduced, modes, omegas_list).max(axis=0)
    enough = np.flatnonzero(error <= TRUNCATION_TOL)
    return int(max(least, enough[0] if enough.size else basis.n_modes))


def campbell(
    matrices: SystemMatrices,
    model: DriveTrain,
    basis: ModalBasis,
    speeds_rpm: Sequence[float],
    ratios: Mapping[str, float],
    method: str = "projected",
    n_tracks: int | None = None,
    frequency_limit: float | None = None,
    modes: Sequence[int] | None = None,
    tracked_top: float | None = None,
    reduced: ReducedModel | None = None,
) -> Campbell:
    """Campbell diagram over input speeds (see the module docstring).

    Parameters
    ----------
    matrices, model : assembled model and its drive train
    basis : mean-system modes (projection basis of ``"projected"``; mode indices of
        ``mean_mode`` for both methods)
    speeds_rpm : input-shaft speeds [rpm], increasing; sample finely enough for tracking
    ratios : shaft speed per unit input speed [1] (:func:`speed_ratios`)
    method : "projected" or "full"
    n_tracks : number of tracked modes (default: the modes at the first speed with
        f ≤ ``frequency_limit``, or all of them); ignored with ``modes``
    frequency_limit : [Hz] limit for the default ``n_tracks`` (None: the basis limit)
    modes : indices of the mean-system modes to track (:func:`tracked_modes`), each followed
        from the complex mode it dominates at the first speed; the projected solver then
        uses only the basis modes of :func:`campbell_basis_size` (up to ≥
        :data:`BASIS_FACTOR` × ``tracked_top`` and an estimated truncation error ≤
        :data:`TRUNCATION_TOL`)
    tracked_top : highest frequency the tracked modes reach [Hz] (default: the highest of
        their mean-system frequencies)
    reduced : :func:`project` of ``basis`` when already computed
    """
    speeds = np.asarray(speeds_rpm, dtype=float)
    if speeds.ndim != 1 or speeds.size == 0 or np.any(np.diff(speeds) <= 0):
        raise ValueError("speeds_rpm must be a non-empty increasing 1-D sequence")
    if method not in ("projected", "full"):
        raise ValueError(f"unknown method {method!r}")
    chosen = None if modes is None else np.asarray(modes, dtype=int)
    if chosen is not None and (chosen.size == 0 or chosen.min() < 0
                               or chosen.max() >= basis.n_modes):
        raise ValueError("modes must be non-empty indices of the basis modes")
    kbar = np.asarray(matrices.mesh_stiffness, float)
    d = sp.csr_matrix(matrices.mesh_vectors)
    if method == "projected":
        reduced = project(basis, matrices) if reduced is None else reduced
        if chosen is not None:
            top = (float(basis.frequencies[chosen].max()) if tracked_top is None
                   else float(tracked_top))
            spins = [shaft_speeds(ratios, 0.0), shaft_speeds(ratios, float(np.abs(speeds).max()))]
            reduced = truncate(reduced, campbell_basis_size(basis, reduced, chosen, top, spins))
    else:
        reduced = None
    sense = 1.0 if speeds[np.argmax(np.abs(speeds))] >= 0 else -1.0
    limit = frequency_limit if frequency_limit is not None else basis.frequency_limit
    # below 1e-3 × the lowest elastic mode: the kinematic mode (full state space only)
    floor = 1e-3 * float(basis.frequencies[0]) if basis.n_modes else 0.0
    basis_top = (float(reduced.omega2[-1] ** 0.5 / TWO_PI) if reduced is not None
                 else float(basis.frequencies[-1]))
    complete = basis.complete and (reduced is None or reduced.omega2.size == basis.n_modes)

    # only the modes near the tracks (near_modes) while they are few against the basis
    partial = (chosen is not None and reduced is not None and 4 * chosen.size <= reduced.omega2.size
               and diagonal_stiffness(reduced))

    def eigen(rpm, shifts=None, starts=None):
        """(λ, tracking coordinates, M-weight of the MAC, n_dropped) at one speed; with
        ``shifts``, only the modes near them (:func:`near_modes`, n_dropped −1)."""
        omegas = shaft_speeds(ratios, rpm)
        if reduced is not None and shifts is not None:
            lam, eta, residual = near_modes(reduced, omegas, shifts, starts, tol=NEAR_TOL)
            return lam, eta, None, (-1 if residual <= NEAR_TOL else -2)
        if reduced is not None:
            lam, eta, dropped = projected_modes(reduced, omegas)
            return lam, eta, None, dropped
        lam, psi, dropped = full_modes(matrices, omegas, min_frequency=floor)
        return lam, psi, matrices.mass, dropped

    def details(vec):
        """Shapes ψ and per-mode quantities of the chosen eigenvectors ``vec``."""
        if reduced is not None:
            psi = reduced.shapes @ vec
            strain = np.real(np.einsum("jk,j,jk->k", vec.conj(), reduced.omega2, vec))
            dpsi = reduced.mesh_shapes @ vec
            share = np.abs(vec) ** 2
        else:
            psi = vec
            strain = np.real(np.einsum("ik,ik->k", psi.conj(), matrices.stiffness @ psi))
            dpsi = d @ psi
            share = np.abs(basis.shapes.T @ (matrices.mass @ psi)) ** 2
        idx, lat, fw, bw = _whirl(psi, matrices, model, ratios, sense)
        # the slices of a distributed mesh add up their strain energies
        rho = sum_rows_by_mesh(_complex_rho(dpsi, strain, kbar),
                               getattr(matrices, "row_mesh", None), axis=1)
        return dict(rho=rho, whirl=idx, lateral=lat, forward=fw, backward=bw,
                    mean=np.argmax(share, axis=0))

    dropped0 = -2
    if partial:  # near the chosen mean modes, from their undamped frequencies
        lam0, vec0, weight, dropped0 = eigen(speeds[0], 1j * basis.angular[chosen],
                                             np.eye(reduced.omega2.size)[:, chosen])
    if dropped0 == -2:  # not partial, or not converged: every mode
        lam0, vec0, weight, dropped0 = eigen(speeds[0])
    f0 = lam0.imag / TWO_PI
    if chosen is not None:
        # the complex mode each chosen mean mode dominates at the first speed (largest share
        # of the mass-normalised modal coordinates, one complex mode per mean mode)
        if reduced is not None:
            share = np.abs(vec0[chosen]) ** 2 / np.sum(np.abs(vec0) ** 2, axis=0)
        else:
            mpsi = matrices.mass @ vec0
            share = (np.abs(basis.shapes[:, chosen].T @ mpsi) ** 2
                     / np.real(np.einsum("ik,ik->k", vec0.conj(), mpsi)))
        rows, first_cols = linear_sum_assignment(-share)
        n_tracks = int(chosen.size)
        first = np.full(n_tracks, -1)
        first[rows] = first_cols
        top = float(np.nanmax(f0[first[first >= 0]])) if np.any(first >= 0) else 0.0
    else:
        if n_tracks is None:
            n_tracks = int(np.sum(f0 <= limit)) if limit is not None else f0.size
        n_tracks = int(min(n_tracks, f0.size))
        first = np.arange(n_tracks)
        top = f0[n_tracks - 1] if n_tracks else 0.0
    if n_tracks == 0:  # nothing to track: an empty diagram that says so (no crossings)
        return _no_tracks(speeds, ratios, method, model, reduced, f0, limit)
    if method == "projected" and not complete and top > 0.5 * basis_top:
        warnings.warn(f"projected Campbell: tracked modes reach {top:.0f} Hz but the basis "
                      f"stops at {basis_top:.0f} Hz; keep basis modes up to ≥ 2× "
                      "the tracked range (truncation error)", RuntimeWarning, stacklevel=2)
    shape = (speeds.size, n_tracks)
    freq, zeta, widx, lat, fwd, bwd, mac = (np.full(shape, np.nan) for _ in range(7))
    mean = np.full(shape, -1, dtype=int)
    rho = np.full(shape + (len(model.meshes),), np.nan)
    dropped = np.zeros(speeds.size, dtype=int)
    prev = last = None
    for i, rpm in enumerate(speeds):
        if i == 0:
            lam, cur, dropped[i] = lam0, vec0, dropped0
            cols = first
            mac[0, cols >= 0] = 1.0
        else:
            for attempt in ("near", "all") if partial else ("all",):
                if attempt == "near":  # each track's last eigenvalue as a shift
                    lam, cur, weight, dropped[i] = eigen(rpm, last, prev)
                else:
                    lam, cur, weight, dropped[i] = eigen(rpm)
                width = lam.size if chosen is not None else min(lam.size, 2 * n_tracks + 4)
                cand = np.arange(width)
                mm = mac_matrix(prev, cur[:, cand], weight)
                rows, c = linear_sum_assignment(-mm)
                cols = np.full(n_tracks, -1)
                cols[rows] = cand[c]
                if attempt == "all" or (dropped[i] == -1 and rows.size == n_tracks
                                        and mm[rows, c].min() >= 0.5):
                    break  # else: not converged or a track lost: solve every mode
            mac[i, rows] = mm[rows, c]
        ok = cols >= 0
        sel = cols[ok]
        sol = details(cur[:, sel])
        freq[i, ok] = lam[sel].imag / TWO_PI
        zeta[i, ok] = -lam[sel].real / np.abs(lam[sel])
        widx[i, ok] = sol["whirl"]
        lat[i, ok] = sol["lateral"]
        fwd[i, ok] = sol["forward"]
        bwd[i, ok] = sol["backward"]
        mean[i, ok] = sol["mean"]
        rho[i, ok] = sol["rho"]
        new_prev = cur[:, np.where(ok, cols, 0)]
        new_last = lam[np.where(ok, cols, 0)]
        if prev is not None:
            new_prev[:, ~ok] = prev[:, ~ok]
            new_last[~ok] = last[~ok]
        prev, last = new_prev, new_last
    return Campbell(speeds_rpm=speeds, ratios=dict(ratios), frequencies=freq,
                    damping_ratios=zeta, whirl_index=widx, lateral_share=lat,
                    forward_share=fwd, backward_share=bwd, mesh_ratio=rho,
                    mac=mac, mean_mode=mean, n_dropped=dropped, method=method,
                    mesh_names=mesh_names(model),
                    basis_modes=-1 if reduced is None else int(reduced.omega2.size))


def _no_tracks(speeds, ratios, method, model, reduced, f0, limit) -> Campbell:
    """The Campbell diagram without tracks (n_track = 0) and the note of why: no oscillatory
    mode at the first speed, or none below the tracking limit ``limit`` [Hz]."""
    shape = (speeds.size, 0)
    empty = np.full(shape, np.nan)
    lowest = f"; the lowest is {float(np.min(f0)):.6g} Hz" if f0.size else ""
    why = (f"no oscillatory mode at or below {limit:.6g} Hz at the first speed"
           if limit is not None and f0.size else "no oscillatory mode at the first speed")
    return Campbell(speeds_rpm=speeds, ratios=dict(ratios), frequencies=empty,
                    damping_ratios=empty.copy(), whirl_index=empty.copy(),
                    lateral_share=empty.copy(), forward_share=empty.copy(),
                    backward_share=empty.copy(),
                    mesh_ratio=np.full(shape + (len(model.meshes),), np.nan), mac=empty.copy(),
                    mean_mode=np.full(shape, -1, dtype=int),
                    n_dropped=np.zeros(speeds.size, dtype=int), method=method,
                    mesh_names=mesh_names(model),
                    basis_modes=-1 if reduced is None else int(reduced.omega2.size),
                    note=f"{why}{lowest}: no mode tracked, no critical speed")


def driver_teeth_in_order(model: DriveTrain,
                          driver_teeth: Mapping[str, int] | Sequence[int]) -> np.ndarray:
    """Tooth counts of the driving gears in mesh order [1], from a mapping by mesh name
    (:func:`pipeline.modal.indicators.mesh_names`) or a sequence already in mesh order (the
    ``teeth`` argument of :func:`pipeline.fem.static.mesh_frequency_per_rpm`)."""
    if not isinstance(driver_teeth, Mapping):
        return np.asarray(driver_teeth, dtype=float).reshape(-1)
    names = mesh_names(model)
    missing = [n for n in names if n not in driver_teeth]
    if missing:
        raise KeyError(f"driver tooth counts missing for meshes {missing}")
    return np.array([driver_teeth[n] for n in names], dtype=float)


def critical_speeds(
    diagram: Campbell,
    model: DriveTrain,
    driver_teeth: Mapping[str, int] | Sequence[int],
    harmonics: Sequence[int] = (1, 2, 3),
    labels: Sequence[str] | None = None,
    rho_min: float = 0.0,
    indicators: ModeIndicators | None = None,
) -> tuple[CriticalSpeed, ...]:
    """Every crossing h·fe_m(N) = f_j(N) in the speed range, ranked by decreasing ρ_j,m.

    The crossing speed is found by linear interpolation of f_j − h fe_m between speed
    samples (exact for a straight track), ρ, ζ and the whirl shares interpolated likewise.

    Parameters
    ----------
    diagram : :func:`campbell` result
    model : drive train (mesh drivers)
    driver_teeth : tooth counts of the driving gears, by mesh name or in mesh order; the mesh
        frequencies are fe_m = |N| × :func:`pipeline.fem.static.mesh_frequency_per_rpm`
    harmonics : mesh-frequency harmonics h
    labels : label of each mean-system mode (``ModeIndicators.labels``), for the table
    rho_min : leave out crossings with ρ < rho_min [1]
    indicators : indicators of the mean-system modes: labels (when ``labels`` is None) and
        the mean-system ρ of each row (``rho_mean``)
    """
    if labels is None and indicators is not None:
        labels = indicators.labels
    n = diagram.speeds_rpm
    per_rpm = mesh_frequency_per_rpm(model, diagram.ratios, driver_teeth_in_order(model,
                                                                                driver_teeth))
    fe = np.abs(n)[:, None] * per_rpm[None, :]
    out = []
    for j in range(diagram.frequencies.shape[1]):
        f = diagram.frequencies[:, j]
        for m, name in enumerate(diagram.mesh_names):
            for h in harmonics:
                g = f - h * fe[:, m]
                for i in range(n.size):
                    if not np.isfinite(g[i]):
                        continue
                    if g[i] == 0.0:
                        t, i0, i1 = 0.0, i, i
                    elif i + 1 < n.size and np.isfinite(g[i + 1]) and g[i] * g[i + 1] < 0:
                        t, i0, i1 = g[i] / (g[i] - g[i + 1]), i, i + 1
                    else:
                        continue

                    def lerp(a, i0=i0, i1=i1, t=t):
                        return float((1 - t) * a[i0] + t * a[i1])

                    r = lerp(diagram.mesh_ratio[:, j, m])
                    if r < rho_min:
                        continue
                    mm = int(diagram.mean_mode[i0 if t < 0.5 else i1, j])
                    wl = str(whirl_class(np.array(lerp(diagram.forward_share[:, j])),
                                         np.array(lerp(diagram.backward_share[:, j])),
                                         np.array(lerp(diagram.lateral_share[:, j]))))
                    out.append(CriticalSpeed(
                        input_speed_rpm=lerp(n), frequency_hz=lerp(f), track=j, mean_mode=mm,
                        mesh=name, mesh_index=m, harmonic=int(h), rho=r,
                        damping_ratio=lerp(diagram.damping_ratios[:, j]), whirl=wl,
                        label="" if labels is None or mm < 0 else str(labels[mm]),
                        rho_mean=(float("nan") if indicators is None or mm < 0
                                  else float(indicators.mesh_ratio[mm, m]))))
    out.sort(key=lambda c: (-c.rho, c.input_speed_rpm))
    return tuple(out)


def critical_table(criticals: Sequence[CriticalSpeed]) -> list[dict]:
    """Rows (dicts) of the critical-speed table, for a CSV/HTML writer."""
    return [dict(c.__dict__) for c in criticals]
