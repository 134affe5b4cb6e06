"""Physical viscous damping of a drive train that nothing but the bearings carries to ground.

Mesh forces, shaft forces and gear-body forces are internal: at every instant the bearing
loads to ground balance the inertia of the whole train. For a harmonic line X e^{iωt} of
M q̈ + (C + Σ_s Ω_s G_s) q̇ + K q = F, with E (n_dof × 6) the rigid motions of the whole
unsupported train (unit translations along X, Y, Z; unit rotations about the X, Y, Z axes
through the origin: u = e × p, θ = e at a node at p), the bearing loads to ground
F_B = K_B q_B + C_B q̇_B (the load of the shaft on the housing, at the bearing node p_b) obey

    Σ_b F_b = Eᵀ_F F + ω² Eᵀ_F M X,
    Σ_b (p_b × F_b + M_b) = Eᵀ_M F + ω² Eᵀ_M M X − iω Σ_s Ω_s Eᵀ_M G_s X          (1)

(E_F, E_M the translation and rotation columns; the gyroscopic moments need bearing moments).
This holds only if every other damping force is internal: C_int E = 0. Then C = C_int + C_B.

Internal damping forms (this module): stiffness-proportional damping β_g K_g of an element
group g, K_g its unsupported stiffness: a shaft's beam elements (β_s K_s, the shaft's
``stiffness_damping``), a mesh (β_m k̄_m DᵀD, added to c_m), a coupling between shafts (β K_e);
and for a shaft the relative-mass damping α_s M̃_s (the shaft's mass with its own six rigid
motions removed, :func:`pipeline.fem.assembly.shaft_damping`). β_g K_B of a bearing to ground
is bearing damping, added to the bearing's C_B (so it appears in the bearing loads).
M Φ diag(2ζω) Φᵀ M of the supported train and α M are *not* internal: they act on the
inertial ground, which no bearing carries, and break (1).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp

from .assembly import (
    _bearing_blocks,
    _Triplets,
    damping_matrix,
    dofs_of,
    node_rigid_motions,
    shaft_stiffness,
)
from .bearing import link_element
from .model import DriveTrain

GROUP_KINDS = ("shaft", "mesh", "bearing")


@dataclass(frozen=True)
class DampingGroup:
    """A group of elements sharing one stiffness-proportional damping coefficient β_g [s].

    name : label, ``"<kind>:<name>"`` (e.g. ``"shaft:input"``, ``"mesh:spur"``,
        ``"bearing:B5"``)
    kind : one of :data:`GROUP_KINDS`
    members : indices into ``model.shafts``, ``model.meshes`` or ``model.bearings``
    """

    name: str
    kind: str
    members: tuple[int, ...]

    def __post_init__(self):
        if self.kind not in GROUP_KINDS:
            raise ValueError(f"damping group kind must be one of {GROUP_KINDS}, got "
                             f"{self.kind!r}")


def damping_groups(model: DriveTrain) -> tuple[DampingGroup, ...]:
    """One group per shaft (its beam elements), per mesh and per bearing or coupling."""
    out = [DampingGroup(f"shaft:{s.name}", "shaft", (i,)) for i, s in enumerate(model.shafts)]
    out += [DampingGroup(f"mesh:{m.name or i}", "mesh", (i,)) for i, m in enumerate(model.meshes)]
    out += [DampingGroup(f"bearing:{b.name or i}", "bearing", (i,))
            for i, b in enumerate(model.bearings)]
    return tuple(out)


def group_stiffness(model: DriveTrain, group: DampingGroup) -> sp.csr_matrix:
    """Stiffness K_g [N/m …] of a group's elements alone (global DoF numbering)."""
    if group.kind == "shaft":
        return sp.csr_matrix(sum((shaft_stiffness(model, model.shafts[i]) for i in group.members),
                                 sp.csr_matrix((model.n_dof, model.n_dof))))
    t = _Triplets(model.n_dof)
    if group.kind == "mesh":
        for i in group.members:
            m = model.meshes[i]
            t.add(np.concatenate([dofs_of(m.nodes[0]), dofs_of(m.nodes[1])])[None],
                  (m.stiffness * np.outer(m.vector, m.vector))[None])
    else:
        for i in group.members:
            b = model.bearings[i]
            if b.other is None:
                t.add(dofs_of(b.node)[None], np.asarray(b.stiffness, float)[None])
            else:
                t.add(np.concatenate([dofs_of(b.node), dofs_of(b.other)])[None],
                      link_element(b.stiffness, model.nodes[b.node].position,
                                   model.nodes[b.other].position, b.point)[None])
    return t.csr()


def with_group_damping(model: DriveTrain, groups, stiffness_coefficients,
                       mass_coefficients=None) -> DriveTrain:
    """The drive train with β_g K_g (and α_g M̃_g for shafts) added to each group's damping.

    Shafts: ``stiffness_damping`` += β_g, ``mass_damping`` += α_g; meshes: c_m += β_g k̄_m
    [N·s/m]; bearings and couplings: C_B += β_g K_B (6 × 6, housing frame; part of the
    bearing loads).

    Parameters
    ----------
    groups : sequence of :class:`DampingGroup`
    stiffness_coefficients : β_g [s], one per group, ≥ 0
    mass_coefficients : α_g [1/s], one per group, ≥ 0, non-zero for shaft groups only
        (None: zeros)
    """
    beta = np.asarray(stiffness_coefficients, dtype=float).ravel()
    alpha = (np.zeros(beta.size) if mass_coefficients is None
             else np.asarray(mass_coefficients, dtype=float).ravel())
    if beta.size != len(groups) or alpha.size != len(groups):
        raise ValueError(f"{beta.size} and {alpha.size} coefficients for {len(groups)} damping "
                         "groups")
    if not (np.all(np.isfinite(beta)) and np.all(np.isfinite(alpha))
            and np.all(beta >= 0) and np.all(alpha >= 0)):
        raise ValueError(f"damping coefficients must be finite and ≥ 0, got β = "
                         f"{beta.tolist()}, α = {alpha.tolist()}")
    if any(a > 0 and g.kind != "shaft" for g, a in zip(groups, alpha, strict=True)):
        raise ValueError("relative-mass damping α_g applies to shaft groups only")
    shafts, meshes, bearings = list(model.shafts), list(model.meshes), list(model.bearings)
    for g, b, a in zip(groups, beta, alpha, strict=True):
        for i in g.members:
            if g.kind == "shaft":
                s = shafts[i]
                shafts[i] = replace(s, stiffness_damping=s.stiffness_damping + float(b),
                                    mass_damping=s.mass_damping + float(a))
            elif g.kind == "mesh":
                m = meshes[i]
                meshes[i] = replace(m, damping=m.damping + float(b) * m.stiffness)
            else:
                br = bearings[i]
                bearings[i] = replace(br, damping=np.asarray(br.damping, float)
                                      + float(b) * np.asarray(br.stiffness, float))
    return replace(model, shafts=tuple(shafts), meshes=tuple(meshes), bearings=tuple(bearings))


def rigid_motions(model: DriveTrain) -> np.ndarray:
    """E (n_dof × 6) [m, rad]: unit translations along X, Y, Z and unit small rotations about
    the X, Y, Z axes through the housing origin (u = e × p, θ = e at each node at p)."""
    return node_rigid_motions([n.position for n in model.nodes])


def ground_damping(model: DriveTrain) -> sp.csr_matrix:
    """Damping of the bearings to ground alone, C_B assembled [N·s/m …]."""
    t = _Triplets(model.n_dof)
    for (dofs, mat), b in zip(_bearing_blocks(model, "damping"), model.bearings, strict=True):
        if b.other is None:
            t.add(dofs[None], mat[None])
    return t.csr()


def ground_leak(model: DriveTrain, damping: sp.spmatrix | None = None) -> float:
    """‖(C − C_B,ground) E‖ / (‖C‖ ‖E‖) [1], 0 up to rounding for internal damping.

    ``damping`` : C to check (default: the model's physical damping, :func:`damping_matrix`).
    A value above ~1e-12 means part of C acts on the inertial ground (α M, modal damping of
    the supported train), which breaks the bearing-load balance (1) of the module docstring.
    """
    c = damping_matrix(model) if damping is None else sp.csr_matrix(damping)
    e = rigid_motions(model)
    internal = c - ground_damping(model)
    scale = max(float(abs(c).max()) if c.nnz else 0.0, 1e-300) * np.abs(e).max()
    return float(np.abs(internal @ e).max(initial=0.0) / scale)
