"""Mode indicators of the mean system: mesh strain-energy ratios, energy fractions, labels.

* Mesh strain-energy ratio (docs/modes.md §2, after Rigaud and
  Perret-Liaudet): ρ_j,m = k̄_m (D_m φ_j)² / (φ_jᵀ K̄ φ_j), the share of mode j's strain energy
  stored in mesh m. Σ_j ρ_j,m over all elastic modes = k̄_m D_m K̄⁺ D_mᵀ (= 1 for a pair free
  in torsion); near resonance DTE/STE ≈ ρ_j / (2ζ_j). High-ρ modes are the critical modes.
* Strain-energy fractions per component: each shaft's beam elements (φᵀ K_s φ with K_s the
  stiffness of that shaft's elements alone), each bearing/coupling (Δᵀ K_B Δ with Δ = T φ the
  relative motion at the bearing, :func:`pipeline.fem.bearing.link_transform`) and each mesh
  (k̄ (Dφ)²). They sum to 1 (K̄ is the sum of the components).
* Kinetic-energy fractions per shaft: φᵀ M φ restricted to a shaft's DoFs (M holds no
  coupling between shafts: beams, disks and inertias sit on one shaft each).
* Motion type about each shaft's own axis (kinetic energy of the local DoF types): axial
  (translation along the axis), torsional (rotation about it), bending (lateral translations
  and tilts). A mode's label names the dominant type and the dominant shaft, e.g.
  ``"torsional (pinion)"``, or ``"coupled bending/torsional (wheel)"`` when no type carries
  ``dominance`` of the energy.
* Bearing participation: strain-energy fraction of each bearing and the modal bearing load
  F_B = K_B T φ_j per unit modal coordinate η_j [m·√kg] (q = φ_j η_j): Fx, Fy, Fz in
  N/(m·√kg) and Mx, My, Mz in N·m/(m·√kg), housing frame
  (:func:`pipeline.fem.static.bearing_load_operators`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp

from pipeline.fem.assembly import SystemMatrices, dofs_of, stiffness_matrix, sum_rows_by_mesh
from pipeline.fem.bearing import link_transform
from pipeline.fem.frames import local_frame
from pipeline.fem.model import DriveTrain
from pipeline.fem.static import bearing_load_operators, solve_static

from .eigen import ModalBasis

MOTION_TYPES = ("axial", "bending", "torsional")


@dataclass(frozen=True, eq=False)
class ModeIndicators:
    """Energy indicators of the modes of a :class:`ModalBasis` (all fractions [1]).

    Attributes
    ----------
    mesh_ratio : (n_modes, n_mesh) ρ_j,m
    shaft_strain : (n_modes, n_shaft) strain-energy fraction in each shaft's beam elements
    bearing_strain : (n_modes, n_bearing) strain-energy fraction in each bearing/coupling
    kinetic : (n_modes, n_shaft) kinetic-energy fraction of each shaft (disks, inertias
        included)
    motion : (n_modes, n_shaft, 3) kinetic-energy fraction by motion type (MOTION_TYPES
        order: axial, bending, torsional) about each shaft's own axis
    bearing_force : (n_modes, n_bearing, 6) modal bearing load K_B T φ_j per unit modal
        coordinate [N/(m·√kg), N·m/(m·√kg)]: load of the shaft on the housing, housing frame
    labels : per mode, e.g. "torsional (pinion)"
    dominant_shaft : per mode, shaft with the largest kinetic-energy fraction
    shaft_names, bearing_names, mesh_names : column names
    """

    mesh_ratio: np.ndarray
    shaft_strain: np.ndarray
    bearing_strain: np.ndarray
    kinetic: np.ndarray
    motion: np.ndarray
    bearing_force: np.ndarray
    labels: tuple[str, ...]
    dominant_shaft: tuple[str, ...]
    shaft_names: tuple[str, ...]
    bearing_names: tuple[str, ...]
    mesh_names: tuple[str, ...]

    @property
    def mesh_strain(self) -> np.ndarray:
        """(n_modes, n_mesh) strain-energy fraction of each mesh (= ``mesh_ratio``)."""
        return self.mesh_ratio

    @property
    def total_strain(self) -> np.ndarray:
        """(n_modes,) sum of every component's fraction (1 up to rounding: a check)."""
        return (self.shaft_strain.sum(axis=1) + self.bearing_strain.sum(axis=1)
                + self.mesh_ratio.sum(axis=1))


def bearing_names(model: DriveTrain) -> tuple[str, ...]:
    """Bearing names in model order; unnamed ones become ``bearing{i}``."""
    return tuple(b.name or f"bearing{i}" for i, b in enumerate(model.bearings))


def mesh_names(model: DriveTrain) -> tuple[str, ...]:
    """Mesh names in model order; unnamed ones become ``mesh{i}``."""
    return tuple(me.name or f"mesh{i}" for i, me in enumerate(model.meshes))


def mesh_energy_ratio(shapes: np.ndarray, matrices: SystemMatrices) -> np.ndarray:
    """ρ_j,m = k̄_m (D_m φ_j)² / (φ_jᵀ K̄ φ_j) (docs/modes.md §2), array (n_modes, n_mesh) [1].

    ``shapes`` (n_dof, n_modes) need not be normalised. Zero-strain-energy columns (rigid
    motions) raise ``ValueError``.
    """
    phi = np.asarray(shapes, dtype=float)
    if phi.ndim == 1:
        phi = phi[:, None]
    strain = np.einsum("ij,ij->j", phi, matrices.stiffness @ phi)
    if np.any(strain <= 0):
        raise ValueError("a shape carries no strain energy (rigid motion): ρ undefined")
    dphi = np.asarray(matrices.mesh_vectors @ phi)  # (n_row, n_modes)
    rho = (np.asarray(matrices.mesh_stiffness)[:, None] * dphi**2 / strain).T
    # a mesh distributed over the face width: the strain energies of its slices add up
    return sum_rows_by_mesh(rho, getattr(matrices, "row_mesh", None), axis=1)


def mesh_ratio_sum(matrices: SystemMatrices, rigid_shapes: np.ndarray | None = None) -> np.ndarray:
    """Exact Σ_j ρ_j,m over all elastic modes: k̄_m D_m K̄⁺ D_mᵀ (n_mesh,) [1].

    K̄⁺ D_mᵀ is the static solution orthogonal to the rigid modes (D_m annihilates them, so
    D_mᵀ is self-equilibrated; :func:`pipeline.fem.static.solve_static`). ``rigid_shapes``: a
    basis of the null space of K̄ (any normalisation); None for a nonsingular K̄.
    """
    d = sp.csr_matrix(matrices.mesh_vectors)
    if d.shape[0] == 0:
        return np.zeros(0)
    basis = np.zeros((d.shape[1], 0)) if rigid_shapes is None else np.linalg.qr(rigid_shapes)[0]
    x = solve_static(matrices.stiffness, d.T.toarray(), basis=basis)
    rows = np.asarray(matrices.mesh_stiffness) * np.einsum("mi,im->m", d.toarray(), x)
    return sum_rows_by_mesh(rows, getattr(matrices, "row_mesh", None))


def _shaft_stiffness(model: DriveTrain) -> dict[str, sp.csr_matrix]:
    """Stiffness of each shaft's beam elements alone (assembled from a sub-model)."""
    bare = replace(model, disks=(), bearings=(), inertias=(), meshes=())
    out = {}
    for s in model.shafts:
        shafts = tuple(x if x.name == s.name else replace(x, elements=()) for x in model.shafts)
        out[s.name] = stiffness_matrix(replace(bare, shafts=shafts), include_meshes=False)
    return out


def _bearing_transforms(model: DriveTrain) -> list[tuple[np.ndarray, np.ndarray]]:
    """(global DoFs, T) per bearing with Δ = T q_local the relative motion at the bearing."""
    out = []
    for b in model.bearings:
        if b.other is None:
            out.append((dofs_of(b.node), np.eye(6)))
        else:
            t = link_transform(model.nodes[b.node].position, model.nodes[b.other].position,
                               b.point)
            out.append((np.concatenate([dofs_of(b.node), dofs_of(b.other)]), t))
    return out


def _shaft_dofs(model: DriveTrain) -> dict[str, np.ndarray]:
    names = np.array([n.shaft for n in model.nodes], dtype=object)
    return {s.name: np.flatnonzero(names == s.name) for s in model.shafts}


def _motion_energy(phi: np.ndarray, mphi: np.ndarray, model: DriveTrain,
                   nodes: np.ndarray, axis) -> np.ndarray:
    """(n_modes, 3) kinetic energy (axial, bending, torsional) of the given nodes about
    ``axis``: Σ over local DoF types of φ_i (Mφ)_i in the shaft's local frame."""
    r = local_frame(axis)
    p = phi.reshape(len(model.nodes), 6, -1)[nodes]
    q = mphi.reshape(len(model.nodes), 6, -1)[nodes]
    pt, qt = np.einsum("ij,njm->nim", r, p[:, :3]), np.einsum("ij,njm->nim", r, q[:, :3])
    pr, qr = np.einsum("ij,njm->nim", r, p[:, 3:]), np.einsum("ij,njm->nim", r, q[:, 3:])
    axial = np.sum(pt[:, 0] * qt[:, 0], axis=0)
    bending = np.sum(pt[:, 1:] * qt[:, 1:], axis=(0, 1)) + np.sum(pr[:, 1:] * qr[:, 1:],
                                                                   axis=(0, 1))
    torsion = np.sum(pr[:, 0] * qr[:, 0], axis=0)
    return np.stack([axial, bending, torsion], axis=1)


def mode_label(motion: np.ndarray, kinetic: np.ndarray, shaft_names, dominance: float = 0.6
               ) -> tuple[str, str]:
    """Label of one mode from its motion-type energies (n_shaft, 3) and kinetic fractions.

    Returns (label, dominant shaft): the motion type with the largest share of the whole
    mode's kinetic energy, and the shaft with the largest kinetic-energy fraction; below
    ``dominance`` [1] the two leading types are named, "coupled a/b".
    """
    total = motion.sum(axis=0)
    share = total / max(total.sum(), 1e-300)
    order = np.argsort(share)[::-1]
    shaft = str(shaft_names[int(np.argmax(kinetic))])
    if share[order[0]] >= dominance:
        kind = MOTION_TYPES[order[0]]
    else:
        a, b = sorted((MOTION_TYPES[order[0]], MOTION_TYPES[order[1]]))
        kind = f"coupled {a}/{b}"
    return f"{kind} ({shaft})", shaft


def mode_indicators(basis: ModalBasis, matrices: SystemMatrices, model: DriveTrain,
                    dominance: float = 0.6) -> ModeIndicators:
    """Every indicator of the modes in ``basis`` (see the module docstring).

    Parameters
    ----------
    basis : mean-system modes (:func:`pipeline.modal.eigen.mean_modes`)
    matrices : the assembled ``model``
    model : the drive train (component matrices are assembled from it)
    dominance : motion-type share above which a mode is labelled by one type [1]
    """
    phi = basis.shapes
    k = matrices.stiffness
    strain = np.einsum("ij,ij->j", phi, k @ phi)
    rho = mesh_energy_ratio(phi, matrices)
    shaft_k = _shaft_stiffness(model)
    names = tuple(s.name for s in model.shafts)
    shaft_strain = np.stack([np.einsum("ij,ij->j", phi, shaft_k[n] @ phi) / strain
                             for n in names], axis=1) if names else np.zeros((phi.shape[1], 0))
    b_strain, b_force = [], []
    bk_op, _ = bearing_load_operators(model)
    for i, ((dofs, t), b) in enumerate(zip(_bearing_transforms(model), model.bearings,
                                           strict=True)):
        delta = t @ phi[dofs]
        kb = np.asarray(b.stiffness, dtype=float)
        b_strain.append(np.einsum("im,ij,jm->m", delta, 0.5 * (kb + kb.T), delta) / strain)
        b_force.append(np.asarray(bk_op[6 * i: 6 * i + 6] @ phi).T)
    n_modes = phi.shape[1]
    bearing_strain = np.stack(b_strain, axis=1) if b_strain else np.zeros((n_modes, 0))
    bearing_force = np.stack(b_force, axis=1) if b_force else np.zeros((n_modes, 0, 6))
    mphi = matrices.mass @ phi
    kin_total = np.einsum("ij,ij->j", phi, mphi)
    sdofs = _shaft_dofs(model)
    kinetic = np.zeros((n_modes, len(names)))
    motion = np.zeros((n_modes, len(names), 3))
    for c, s in enumerate(model.shafts):
        nodes = sdofs[s.name]
        gd = (6 * nodes[:, None] + np.arange(6)).ravel()
        kinetic[:, c] = np.einsum("ij,ij->j", phi[gd], mphi[gd]) / kin_total
        motion[:, c] = _motion_energy(phi, mphi, model, nodes, s.axis) / kin_total[:, None]
    labels, dominant = [], []
    for j in range(n_modes):
        lab, sh = mode_label(motion[j], kinetic[j], names, dominance)
        labels.append(lab)
        dominant.append(sh)
    return ModeIndicators(
        mesh_ratio=rho, shaft_strain=shaft_strain, bearing_strain=bearing_strain,
        kinetic=kinetic, motion=motion, bearing_force=bearing_force, labels=tuple(labels),
        dominant_shaft=tuple(dominant), shaft_names=names, bearing_names=bearing_names(model),
        mesh_names=mesh_names(model),
    )


def critical_modes(indicators: ModeIndicators, threshold: float = 0.05) -> np.ndarray:
    """Indices of the modes whose ρ_j,m exceeds ``threshold`` [1] for some mesh, by
    decreasing max_m ρ_j,m (the "critical modes" of docs/modes.md §2)."""
    top = indicators.mesh_ratio.max(axis=1) if indicators.mesh_ratio.size else np.zeros(0)
    idx = np.flatnonzero(top > threshold)
    return idx[np.argsort(top[idx])[::-1]]
