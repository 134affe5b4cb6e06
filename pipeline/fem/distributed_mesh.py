"""Mesh element distributed over the face width: S slices, each a mesh vector D_s.

The single-point element k̄ DᵀD (:mod:`pipeline.fem.mesh_vector`) has no stiffness against a
relative tilt of the two gears about an axis in the plane of contact and a fixed load
centroid, so the moment of the mesh force about the gear nodes never fluctuates. Cut the face
width b into S slices (Velex & Maatar 1996, JSV 191(5), the thin-slice model of
:mod:`pipeline.gears.slices`): slice s sits at face position ξ_s (0 at the mesh point P,
along the face direction f, +ξ towards +f) and carries its share of the mesh stiffness,

    P_s = P + ξ_s f,   D_s = [wᵀ, (r₁ₛ × w)ᵀ, −wᵀ, −(r₂ₛ × w)ᵀ],   r_is = P_s − c_i,
    K_m = Σ_s k̄ (w_s/c) D_sᵀ D_s,   Σ_s w_s = 1,   c = Σ_s w_s λ_s² (1 for cylindrical),

with the same force direction w as the single point (the transverse line-of-action unit
vector plus the helix term, or the bevel normal at the mean point, taken constant along the
face). f = a₁ (the driver's axis vector) for cylindrical gears; for bevel gears f = g, the
pitch generator from the apex (toe → heel), so that a slice at cone distance R_m + ξ_s has the
torsional levers scaled by λ_s = (R_m + ξ_s)/R_m (λ_s = 1 for cylindrical gears; in general
λ_s = a₁·(r₁ₛ × w) / a₁·(r₁ × w)). The transmission error is a rotation, so slice s sees the
approach λ_s δ_s,m of the mesh's STE δ_s,m, and its stiffness k̄ w_s/c keeps the torsional
mesh stiffness k̄ r² of the single point (bevel: c = 1 + b²/(12 R_m²)). With a uniform share
of the lines the slice rows are, at the mesh order n,

    K_s,n = (w_s/c) K_n,   S_s,n = λ_s S_n (+ e_s at n = 0),   W_s = (w_s/c) λ_s W,

so that Σ_s W_s λ_s = W (the driver torque) and a rigid rotation accommodates the STE of
every slice exactly (the quasi-static limit D q = STE holds slice by slice).

Because n·(θ × r) = θ·(r × n), every D_s still annihilates the rigid motions of the pair,
and the kinematic rotation of the train (the torsional levers a_i·(r_is × w) do not change
along a cylinder generator; along a cone generator both scale with R) gives δ_s = 0: the
rigid kinematic mode is unchanged.

Quadrature: Gauss–Legendre points on [−b/2, b/2], ξ_s = (b/2) x_s, w_s = W_s/2. They make the
element exact for the uniform elastic foundation (stiffness k̄/b per unit face width) with a
linear or quadratic approach across the face from S = 2: Σ w_s ξ_s = 0 and
Σ w_s ξ_s² = b²/12, so a relative tilt θ about the tilt axis t = unit(f × w) produces

    F = Σ_s k̄ w_s δ_s = k̄ δ̄,   M = Σ_s k̄ w_s δ_s ξ_s = k̄ (b²/12) θ |f × w|,

(|f × w| = 1 for cylindrical gears: the transverse part of w is a unit vector), tilting
stiffness k̄ b²/12 and load centroid e = M/F (cylindrical gears; bevel gears: the same with
the shares w_s/c). S = 1 is the point ξ = 0, w = 1: the
single-point element exactly. (Uniform midpoints would give b²/12 (1 − 1/S²).)

Initial separations (lead modifications and misalignment, removals along the transverse line
of action, :func:`pipeline.gears.modifications.lead_removal`), at y = ξ_s:

    e_s = C_β,1 (2y/b)² + C_β,2 (2y/b)² + (f_Hβ,1 + f_Hβ,2 + f_ma) y/b − ē,   ē = Σ_s w_s e_s.

The weighted mean ē is removed: the mean separation is part of the loaded STE of the tooth
contact model (a zero-mean separation changes neither the mean approach nor the mean load of
a fully loaded linear foundation, so only the redistribution is added here, never counted
twice). A slice then transmits W_s = k̄ (w_s/c) (D_s q − e_s) (compression positive): the linear
element assumes every slice stays in contact. A negative W_s means that slice has opened and
the linear load distribution is invalid there; :func:`open_slices` reports them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .frames import unit
from .mesh_vector import MeshGeometry, mesh_vector_from

#: [1] largest slice count of one mesh element (the quadrature is exact for any smooth lead
#: shape long before; more slices only cost rows in the dynamic solvers)
MAX_SLICES = 50


@dataclass(frozen=True, eq=False)
class MeshSlices:
    """The slices of one distributed mesh element.

    positions : ξ_s (S,) face positions from the mesh point along ``face`` [m]
    weights : w_s (S,) quadrature weights (shares of the face width), Σ w_s = 1 [1]
    levers : λ_s (S,) torsional lever of the slice over that of the mesh point [1]
    vectors : D_s (S, 12) slice mesh vectors over the DoFs of the two gear nodes [1, m]
    gaps : e_s (S,) initial separations (zero weighted mean) [m]
    face : f, unit vector of the face direction [1]
    face_width : b [m]
    stiffness_shares : None for the uniform shares w_s/c; else the rows' own shares of k̄
        (S,), Σ = 1, from the tooth contact (:mod:`pipeline.excitation.face`) [1]
    """

    positions: np.ndarray
    weights: np.ndarray
    levers: np.ndarray
    vectors: np.ndarray
    gaps: np.ndarray
    face: np.ndarray
    face_width: float
    stiffness_shares: np.ndarray | None = None

    @property
    def count(self) -> int:
        return int(self.positions.size)

    @property
    def shares(self) -> np.ndarray:
        """Stiffness shares (S,) [1], slice stiffness = k̄ × share: w_s / Σ w_s λ_s² (uniform),
        or ``stiffness_shares`` when the tooth contact gave them."""
        if self.stiffness_shares is not None:
            return self.stiffness_shares
        return self.weights / float(self.weights @ self.levers**2)


def face_slices(face_width: float, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre slice positions ξ_s [m] (0 at mid face) and weights w_s [1] (Σ = 1).

    Parameters
    ----------
    face_width : b [m], > 0
    count : S, 1 ≤ S ≤ :data:`MAX_SLICES`
    """
    if not face_width > 0:
        raise ValueError(f"face width must be > 0 m, got {face_width!r}")
    if int(count) != count or not 1 <= count <= MAX_SLICES:
        raise ValueError(f"slice count must be an integer 1…{MAX_SLICES}, got {count!r}")
    x, w = np.polynomial.legendre.leggauss(int(count))
    return 0.5 * face_width * x, 0.5 * w


def slice_vectors(point: ArrayLike, direction: ArrayLike, face: ArrayLike,
                  positions: ArrayLike, center_1: ArrayLike, center_2: ArrayLike) -> np.ndarray:
    """D_s (S, 12) of the contact points P + ξ_s f (same w; see the module docstring).

    point : P [m]; direction : w [1]; face : f [1] (normalised here); positions : ξ_s [m];
    center_1, center_2 : gear nodes [m]
    """
    p = np.asarray(point, float)
    f = unit(face)
    return np.array([mesh_vector_from(p + xi * f, direction, center_1, center_2)
                     for xi in np.atleast_1d(np.asarray(positions, float))]).reshape(-1, 12)


def lead_gaps(positions: ArrayLike, weights: ArrayLike, face_width: float,
              crowning: float = 0.0, slope: float = 0.0, misalignment: float = 0.0
              ) -> np.ndarray:
    """Slice separations e_s [m], weighted mean removed (see the module docstring).

    crowning : C_β,1 + C_β,2, lead crowning of both flanks [m] (zero at mid face)
    slope : f_Hβ,1 + f_Hβ,2, helix slope deviations of both flanks [m] (+y end minus −y end)
    misalignment : f_ma, separation difference +y end minus −y end [m]
    """
    y = np.asarray(positions, float)
    w = np.asarray(weights, float)
    e = crowning * (2.0 * y / face_width) ** 2 + (slope + misalignment) * y / face_width
    return e - float(w @ e)


def distributed_mesh(geometry: MeshGeometry, center_1: ArrayLike, center_2: ArrayLike,
                     face_width: float, count: int, crowning: float = 0.0, slope: float = 0.0,
                     misalignment: float = 0.0, shares: ArrayLike | None = None,
                     gaps: ArrayLike | None = None) -> MeshSlices:
    """The slices of a mesh of :mod:`pipeline.fem.mesh_vector` geometry (face direction
    ``geometry.face``), S = ``count`` Gauss points over ``face_width`` [m]; lead terms [m] as
    :func:`lead_gaps`. ``shares`` (S,) [1] and ``gaps`` (S,) [m] from the tooth contact
    (:class:`pipeline.excitation.face.FaceRows`, cylindrical meshes) replace the uniform
    shares and the lead gaps (the tooth contact already holds the lead terms, so these must
    then be zero): shares Σ = 1, positive; Σ_s share_s gap_s = 0."""
    if geometry.face is None:
        raise ValueError("the mesh geometry has no face direction")
    xi, w = face_slices(face_width, count)
    vec = slice_vectors(geometry.point, geometry.direction, geometry.face, xi, center_1,
                        center_2)
    if geometry.axis_1 is None:
        raise ValueError("the mesh geometry has no driver axis")
    levers = (vec[:, 3:6] @ geometry.axis_1) / geometry.lever_1 if count > 1 else np.ones(1)
    if shares is None:
        if gaps is not None:
            raise ValueError("slice gaps from the tooth contact come with their shares")
        return MeshSlices(xi, w, levers, vec,
                          lead_gaps(xi, w, face_width, crowning, slope, misalignment),
                          unit(geometry.face), float(face_width))
    shares = np.asarray(shares, float).ravel()
    gaps = np.zeros(count) if gaps is None else np.asarray(gaps, float).ravel()
    if shares.size != count or gaps.size != count:
        raise ValueError(f"{shares.size} shares and {gaps.size} gaps for {count} slices")
    if np.any(~(shares > 0)) or abs(shares.sum() - 1.0) > 1e-9:
        raise ValueError(f"slice stiffness shares must be positive and sum to 1, got {shares}")
    if np.any(np.abs(levers - 1.0) > 1e-9):
        raise ValueError("tooth-contact slice shares are for cylindrical meshes (λ_s = 1)")
    if crowning or slope or misalignment:
        raise ValueError("with tooth-contact shares the lead terms are in the gaps already")
    if abs(shares @ gaps) > 1e-9 * np.abs(gaps).max() + 1e-15:   # 1e-15 m: round-off
        raise ValueError("tooth-contact slice gaps must have zero stiffness-weighted mean")
    return MeshSlices(xi, w, levers, vec, gaps, unit(geometry.face), float(face_width),
                      shares)


def tilt_axis(slices: MeshSlices, direction: ArrayLike) -> np.ndarray:
    """Unit tilt axis t = unit(f × w) [1]: a rotation θ of the driver about t relative to the
    driven gear gives the slice approaches δ_s = θ ξ_s |f × w|."""
    return unit(np.cross(slices.face, np.asarray(direction, float)))


def slice_loads(slices: MeshSlices, stiffness: float, pair_displacement: ArrayLike
                ) -> np.ndarray:
    """W_s = k̄ (w_s/c) (D_s q − e_s) [N] (compression positive), q the 12 DoFs of the pair
    (driver node then driven node) [m, rad], possibly with trailing dimensions."""
    q = np.asarray(pair_displacement)
    delta = np.tensordot(slices.vectors, q, axes=(1, 0))
    gaps = slices.gaps.reshape((-1,) + (1,) * (delta.ndim - 1))
    w = slices.shares.reshape(gaps.shape)
    return stiffness * w * (delta - gaps)


def load_centroid(slices: MeshSlices, loads: ArrayLike) -> float:
    """Face position of the resultant, e = Σ ξ_s W_s / Σ W_s [m] (from the mesh point)."""
    w = np.asarray(loads, float)
    return float(slices.positions @ w / w.sum())


def open_slices(loads: ArrayLike, rtol: float = 1e-9) -> np.ndarray:
    """Indices of slices whose load is negative (below −rtol × the largest |W_s|): opened
    contact, where the linear load distribution does not hold."""
    w = np.asarray(loads, float)
    return np.flatnonzero(w < -rtol * max(np.abs(w).max(initial=0.0), 1e-300))
