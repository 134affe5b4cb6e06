"""Face distribution of a mesh's excitation: stiffness and STE of each slice of a mesh element.

A mesh element distributed over the face width (:mod:`pipeline.fem.distributed_mesh`) has S
slice rows at the Gauss points ξ_s of the face, each carrying the share w_s of the face
width. With no tooth-contact data every row gets the same share of the mesh's lines (uniform
shares, :func:`pipeline.dynamics.model.distribute`). The analytic tooth-contact model
(:mod:`pipeline.gears.analytic`, thin slices staggered by the base helix, Velex & Maatar 1996,
JSV 191(5)) knows more: the load W_j(T, θ₁) of each of its J thin slices at face position y_j
(width Δy = b/J) at the three torques of the ``ste`` stage. This module turns that into the
rows of the element.

Slice row s covers the face interval I_s = [−b/2 + b Σ_{i<s} w_i, −b/2 + b Σ_{i≤s} w_i]
(the Gauss weights tile the face), and takes the thin slices' share of it,

    a_sj = |I_s ∩ [y_j − Δy/2, y_j + Δy/2]| / Δy,    Σ_s a_sj = 1,
    W_s(θ₁) = Σ_j a_sj W_j(T₁, θ₁),
    k_s(θ₁) = Σ_j a_sj k_j(θ₁),   k_j = [W_j(T₁(1+s)) − W_j(T₁(1−s))] / [δ(T₁(1+s)) − δ(T₁(1−s))]

(the slice form of eq. 5: ``face_stiffness`` of the stiffness stage), so that Σ_s k_s = k and
Σ_s W_s = W at every angle. On rigid supports every slice of a cylindrical pair sees the same
approach δ (the loaded STE), so the linearised slice law W_s = k_s (δ − g_s) defines the
effective separation of the row,

    g_s(θ₁) = δ(θ₁) − W_s(θ₁)/k_s(θ₁),   g̃_s = g_s − Σ_i k_i g_i / Σ_i k_i,

and the row's STE (the mesh's excitation convention, :mod:`pipeline.dynamics.model`: a row
separation adds to its STE line, as ``row_gap`` does) is

    δ_s,s(θ₁) = δ(θ₁) + g̃_s(θ₁),    so that    Σ_s k_s δ_s,s = k δ   at every angle:

the rows excite the train with the mesh's own total k δ_s, redistributed over the face as the
tooth contact distributes the load. The helix sweeps the contact lines across the face, so
W_s and k_s move with the mesh phase (the moving load centroid), and lead modifications and
misalignment shift the mean distribution; both are now in the rows. With a uniform
distribution (a spur pair without lead terms) g̃_s = 0 and k_s = w_s k: the uniform shares
exactly. The static element takes the mean row stiffness k̄_s = mean(k_s) and the static
separation e_s = mean(k_s g̃_s)/k̄_s (Σ_s k̄_s e_s = 0, as for the lead gaps of the uniform
element), so the static load distribution is the tooth contact's.

A slice interval that carries no load over part of the period (an end opened by crowning or
misalignment) has k_s → 0 there; g_s is then bounded by the floor k_s ≥ 1e-9 k/S (its
product k_s g̃_s, the only thing that excites the train, is exact).

Bevel pairs keep uniform shares: the virtual cylindrical pair of the tooth-contact model has
no cone geometry along the face (:attr:`pipeline.study.pair.AnalyticExcitation.face_resolved`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.signal.fourier import line_amplitudes

#: floor of a row stiffness in the division W_s/k_s, relative to k/S [1]
STIFFNESS_FLOOR = 1e-9


@dataclass(frozen=True, eq=False)
class FaceRows:
    """Rows of one mesh element from the tooth contact (see the module docstring).

    stiffness : k_s(θ₁) (S, n_θ) [N/m]
    ste : δ_s,s(θ₁) (S, n_θ) [m]
    load : W_s(θ₁) (S, n_θ) [N], the tooth-contact load of each row on rigid supports
    mean_stiffness : k̄_s (S,) [N/m]
    gaps : e_s (S,) static separations [m], Σ_s k̄_s e_s = 0
    """

    stiffness: np.ndarray
    ste: np.ndarray
    load: np.ndarray
    mean_stiffness: np.ndarray
    gaps: np.ndarray

    @property
    def shares(self) -> np.ndarray:
        """k̄_s / Σ k̄_s (S,) [1]: the mean stiffness shares of the rows."""
        return self.mean_stiffness / float(self.mean_stiffness.sum())

    def lines(self, mesh_periods: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Orders [1], stiffness lines (S, N) [N/m] and STE lines (S, N) [m] of the rows (DFT
        of the samples, one-sided complex peak amplitudes, :func:`pipeline.signal.fourier.
        line_amplitudes`; the same lines as the stiffness stage takes for the whole mesh)."""
        orders, k = line_amplitudes(self.stiffness, mesh_periods)
        _, s = line_amplitudes(self.ste, mesh_periods)
        return orders, k, s


def interval_shares(face_width: float, face_positions, weights) -> np.ndarray:
    """a_sj (S, J) [1]: the fraction of thin slice j (centres ``face_positions`` y_j [m],
    uniform width b/J) inside the interval of row s (Gauss ``weights`` w_s, Σ w_s = 1)."""
    y = np.asarray(face_positions, float)
    w = np.asarray(weights, float)
    if not face_width > 0 or y.ndim != 1 or y.size == 0:
        raise ValueError("face_width must be > 0 m and face_positions a non-empty 1-D array")
    if abs(w.sum() - 1.0) > 1e-12:
        raise ValueError(f"the row weights must sum to 1, got {w.sum()!r}")
    dy = face_width / y.size
    if np.any(np.abs(np.diff(y) - dy) > 1e-9 * face_width) or abs(y.mean()) > 1e-9 * face_width:
        raise ValueError("face_positions must be the centres of uniform slices over the face")
    edges = -0.5 * face_width + face_width * np.concatenate([[0.0], np.cumsum(w)])
    lo = np.maximum(edges[:-1, None], (y - 0.5 * dy)[None])
    hi = np.minimum(edges[1:, None], (y + 0.5 * dy)[None])
    return np.clip(hi - lo, 0.0, None) / dy


def face_rows(face_width: float, face_positions, weights, face_stiffness, face_load,
              ste) -> FaceRows:
    """The rows of a mesh element from the tooth contact's thin slices.

    Parameters
    ----------
    face_width : b [m]
    face_positions : y_j (J,) [m], thin-slice centres (0 at mid face)
    weights : w_s (S,) [1], the element's Gauss weights (:func:`pipeline.fem.distributed_mesh.
        face_slices`)
    face_stiffness : k_j(θ₁) (n_θ, J) [N/m], slice form of eq. 5
    face_load : W_j(T₁, θ₁) (n_θ, J) [N]
    ste : δ(T₁, θ₁) (n_θ,) [m], the loaded STE of the mesh
    """
    a = interval_shares(face_width, face_positions, weights)
    kj = np.asarray(face_stiffness, float)
    wj = np.asarray(face_load, float)
    delta = np.asarray(ste, float)
    if kj.shape != wj.shape or kj.shape != delta.shape + (a.shape[1],):
        raise ValueError(f"face_stiffness {kj.shape}, face_load {wj.shape} and ste "
                         f"{delta.shape} do not match {a.shape[1]} thin slices")
    k = a @ kj.T                                   # (S, n_θ)
    w = a @ wj.T
    total = k.sum(axis=0)
    if np.any(~(total > 0)):
        raise ValueError("the slices' stiffness does not sum to a positive mesh stiffness")
    floor = STIFFNESS_FLOOR * total / k.shape[0]
    g = delta[None] - w / np.maximum(k, floor[None])
    g_tilde = g - (k * g).sum(axis=0) / total
    mean_k = k.mean(axis=1)
    if np.any(~(mean_k > 0)):
        raise ValueError(f"slice row(s) {np.flatnonzero(~(mean_k > 0)).tolist()} carry no load "
                         "over the whole period (an opened face end): use fewer slices or "
                         "less misalignment or lead slope")
    gaps = (k * g_tilde).mean(axis=1) / mean_k
    return FaceRows(k, delta[None] + g_tilde, w, mean_k, gaps)
