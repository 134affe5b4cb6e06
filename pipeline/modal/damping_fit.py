"""A modal damping ratio turned into physical, internal damping: β_g per element group.

A modal ratio ζ on the modes of the *supported* train, C = M Φ diag(2ζω) Φᵀ M, acts on the
inertial ground (C E ≠ 0 for the rigid motions E of the unsupported train) and so leaks force
out of the bearings (:mod:`pipeline.fem.damping`). Instead, per element group g (each shaft,
each mesh, each bearing or coupling) stiffness-proportional damping, and for each shaft also
relative-mass damping (its mass M̃_s with the shaft's own rigid motions removed),

    C_ζ = Σ_g β_g K_g + Σ_s α_s M̃_s ,   β_g ≥ 0 [s], α_s ≥ 0 [1/s],

is internal (or bearing damping, for a bearing to ground), and gives mode j (undamped mode of
the mean system, φ_jᵀ M φ_j = 1, φ_jᵀ K̄ φ_j = ω_j²) the added modal ratio

    ζ_j = φ_jᵀ C_ζ φ_j / (2 ω_j) = Σ_g β_g ω_j ρ_gj / 2 + Σ_s α_s κ_sj / (2 ω_j) ,           (1)

ρ_gj = φ_jᵀ K_g φ_j / ω_j² the strain-energy fraction of group g in mode j (Σ_g ρ_gj = 1),
κ_sj = φ_jᵀ M̃_s φ_j the kinetic-energy fraction of shaft s's deformation. The β_g ω and α_s/ω
terms are the two Rayleigh forms, made internal; together they can follow a constant ratio
over a band. The coefficients are the non-negative least-squares solution (Lawson & Hanson
1974, ``scipy.optimize.nnls``) of ζ_j / ζ = 1 over the modes j of the band, each mode weighted
alike (relative error). Modes whose strain lies in the bearings of a nearly rigid shaft can
only be damped by β_b ω (ζ_j ∝ ω_j), so the fitted ratios spread: :class:`DampingFit` reports
them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import nnls

from pipeline.fem.assembly import SystemMatrices, node_rigid_motions
from pipeline.fem.damping import DampingGroup, damping_groups, group_stiffness
from pipeline.fem.model import DriveTrain

from .eigen import mean_modes


@dataclass(frozen=True, eq=False)
class DampingFit:
    """Fitted stiffness-proportional damping for a target modal ratio.

    groups : the element groups
    coefficients : β_g (n_group,) [s]
    mass_coefficients : α_g (n_group,) [1/s] (0 but for shaft groups)
    target : ζ asked [1]
    frequencies : f_j (n_mode,) of the modes of the band [Hz]
    ratios : added modal ratios ζ_j (n_mode,) that the coefficients give, eq. (1) [1]
    strain_fractions : ρ_gj (n_mode, n_group) [1]
    band : highest natural frequency of the band [Hz]
    """

    groups: tuple[DampingGroup, ...]
    coefficients: np.ndarray
    mass_coefficients: np.ndarray
    target: float
    frequencies: np.ndarray
    ratios: np.ndarray
    strain_fractions: np.ndarray
    band: float

    @property
    def spread(self) -> tuple[float, float, float]:
        """(min, max, rms) of ζ_j / ζ − 1 over the band [1]."""
        rel = self.ratios / self.target - 1.0
        return float(rel.min()), float(rel.max()), float(np.sqrt(np.mean(rel**2)))

    def summary(self) -> str:
        """One line for the log: band, mode count, ζ_j range and the non-zero β_g."""
        lo, hi, rms = self.spread
        used = ", ".join([f"{g.name} {b:.3g} s" for g, b in
                          zip(self.groups, self.coefficients, strict=True) if b > 0]
                         + [f"{g.name} {a:.3g}/s (relative mass)" for g, a in
                            zip(self.groups, self.mass_coefficients, strict=True) if a > 0])
        return (f"modal ratio {self.target:g} fitted on {self.frequencies.size} modes up to "
                f"{self.band:.6g} Hz: ζ_j = {self.ratios.min():.4g}–{self.ratios.max():.4g} "
                f"({lo:+.0%} to {hi:+.0%} of the target, rms {rms:.0%}); β: {used or 'none'}")


def strain_fractions(model: DriveTrain, matrices: SystemMatrices, shapes: np.ndarray,
                     groups) -> np.ndarray:
    """ρ_gj = φ_jᵀ K_g φ_j / φ_jᵀ K̄ φ_j (n_mode × n_group) [1] (symmetric parts)."""
    phi = np.asarray(shapes, float)
    strain = np.einsum("ij,ij->j", phi, matrices.stiffness @ phi)
    cols = []
    for g in groups:
        k = group_stiffness(model, g)
        k = 0.5 * (k + k.T)
        cols.append(np.einsum("ij,ij->j", phi, k @ phi) / strain)
    return np.stack(cols, axis=1) if cols else np.zeros((phi.shape[1], 0))


def relative_kinetic_fractions(model: DriveTrain, matrices: SystemMatrices,
                               shapes: np.ndarray, groups) -> np.ndarray:
    """κ_sj = φ_jᵀ M̃_s φ_j / φ_jᵀ M φ_j (n_mode × n_group) [1] for shaft groups (0 for the
    others), M̃_s the shaft's mass with its rigid motions removed
    (:func:`pipeline.fem.assembly.shaft_damping`)."""
    phi = np.asarray(shapes, float)
    kinetic = np.einsum("ij,ij->j", phi, matrices.mass @ phi)
    out = np.zeros((phi.shape[1], len(groups)))
    shaft_of = np.array([n.shaft for n in model.nodes], dtype=object)
    for c, g in enumerate(groups):
        if g.kind != "shaft":
            continue
        for i in g.members:
            nodes = np.flatnonzero(shaft_of == model.shafts[i].name)
            idx = (6 * nodes[:, None] + np.arange(6)).ravel()
            m = matrices.mass[idx][:, idx].toarray()
            r = node_rigid_motions([model.nodes[n].position for n in nodes])
            p = phi[idx]
            mp, mr = m @ p, m @ r
            proj = np.linalg.solve(r.T @ mr, mr.T @ p)
            out[:, c] += np.einsum("ij,ij->j", p, mp) - np.einsum("ij,ij->j", mr.T @ p, proj)
    return out / kinetic[:, None]


def fit_modal_ratio(model: DriveTrain, matrices: SystemMatrices, ratio: float,
                    max_frequency: float, groups=None) -> DampingFit:
    """β_g ≥ 0 [s] so that the modes up to ``max_frequency`` [Hz] get added ratios close to
    ``ratio`` ζ [1] (module docstring, eq. 1).

    Parameters
    ----------
    model, matrices : the drive train and its assembled mean system (K̄, M)
    ratio : ζ > 0 [1]
    max_frequency : top of the band [Hz]; at least one elastic mode must lie below it
    groups : element groups (default :func:`pipeline.fem.damping.damping_groups`)

    Raises
    ------
    ValueError : ζ ≤ 0, an empty band, or a fit that leaves a mode of the band undamped.
    """
    if not ratio > 0:
        raise ValueError(f"the modal ratio to fit must be > 0, got {ratio}")
    groups = damping_groups(model) if groups is None else tuple(groups)
    basis = mean_modes(matrices, frequency_limit=max_frequency, model=model)
    if basis.frequencies.size == 0:
        raise ValueError(f"no elastic mode below {max_frequency:.6g} Hz to fit the modal "
                         "ratio on")
    rho = strain_fractions(model, matrices, basis.shapes, groups)
    kappa = relative_kinetic_fractions(model, matrices, basis.shapes, groups)
    w = basis.angular[:, None]
    shafts = [c for c, g in enumerate(groups) if g.kind == "shaft"]
    a = np.hstack([0.5 * w * rho, 0.5 * kappa[:, shafts] / w]) / ratio   # ζ_j/ζ per unit
    scale = np.maximum(a.max(axis=0), 1e-300)                 # column scaling for nnls
    x, _ = nnls(a / scale, np.ones(a.shape[0]))
    x = x / scale
    zeta = ratio * (a @ x)
    if np.any(zeta <= 0):
        j = int(np.argmin(zeta))
        raise ValueError(f"the fitted damping leaves the mode at {basis.frequencies[j]:.6g} Hz "
                         "undamped")
    alpha = np.zeros(len(groups))
    alpha[shafts] = x[len(groups):]
    return DampingFit(groups, x[:len(groups)], alpha, float(ratio), basis.frequencies, zeta,
                      rho, float(max_frequency))
