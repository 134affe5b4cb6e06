"""Sparse assembly of M, K, C, G_s and D of a drive train, and its DoF table.

The drive train is a :class:`pipeline.fem.model.DriveTrain` (frozen dataclasses, SI, housing
frame). Node i owns the global DoFs 6i … 6i + 5 in the order u, v, w, θX, θY, θZ
(:func:`dofs_of`; :class:`DofTable` names every DoF, docs/frames.md §1).

Matrices (docs/equations.md §3, §4)
-----------------------------------
* M: shaft elements (consistent Timoshenko mass), disks, external polar inertias.
* K: shaft elements, bearings and couplings, mean mesh stiffnesses k̄ DᵀD (a mesh distributed
  over the face width: Σ_s k̄ w_s D_sᵀ D_s, :mod:`pipeline.fem.distributed_mesh`).
* C: stiffness-proportional damping β_s K_s of each shaft's elements, bearing damping, mesh
  damping c_m DᵀD (distributed: Σ_s c_m w_s D_sᵀ D_s, the stiffness shares; all internal or
  through the bearings, :mod:`pipeline.fem.damping`), and the library's optional Rayleigh
  α M + β K̄ (α M acts on the inertial ground: not for bearing loads).
* G_s: gyroscopic matrix per unit spin speed of shaft s (its beam elements and disks), about
  the shaft's axis vector; C(Ω) = C + Σ_s Ω_s G_s.
* D: one row per mesh row (n_row × n_dof, sparse), δ_r = D_r q: a single-point mesh owns one
  row (its D), a distributed mesh one row per slice (D_s), rows in mesh order
  (``SystemMatrices.row_mesh`` names the mesh of each row; identity without slices).

Assembly is vectorised: element matrices come in stacks and go into one COO triplet list.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .beam import beam_matrices
from .bearing import link_element
from .disk import disk_gyroscopic, disk_mass, polar_inertia_mass
from .frames import to_housing
from .model import DOF_NAMES, DriveTrain, Shaft

# --------------------------------------------------------------------------- DoF table


def dofs_of(node: int) -> np.ndarray:
    """Global DoF indices 6 node … 6 node + 5."""
    return 6 * int(node) + np.arange(6)


@dataclass(frozen=True, eq=False)
class DofTable:
    """One row per global DoF.

    node [index], shaft [name], station [m], position (n, 3) [m], dof [name in DOF_NAMES].
    """

    node: np.ndarray
    shaft: np.ndarray
    station: np.ndarray
    position: np.ndarray
    dof: np.ndarray

    def __len__(self) -> int:
        return self.node.size

    def index(self, node: int, dof: str) -> int:
        """Global index of DoF ``dof`` (a name of DOF_NAMES) of ``node``."""
        return 6 * int(node) + DOF_NAMES.index(dof)

    def label(self, i: int) -> str:
        return f"{self.shaft[i]}@{self.station[i]:.6g} m:{self.dof[i]}"


def dof_table(model: DriveTrain) -> DofTable:
    """DoF table of ``model`` (node, shaft, station, position, dof name)."""
    nn = len(model.nodes)
    node = np.repeat(np.arange(nn), 6)
    shaft = np.repeat(np.array([n.shaft for n in model.nodes], dtype=object), 6)
    station = np.repeat(np.array([n.station for n in model.nodes], dtype=float), 6)
    position = np.repeat(np.array([n.position for n in model.nodes], dtype=float).reshape(-1, 3),
                         6, axis=0)
    dof = np.tile(np.array(DOF_NAMES, dtype=object), nn)
    return DofTable(node, shaft, station, position, dof)


# --------------------------------------------------------------------------- assembly


class _Triplets:
    def __init__(self, n):
        self.n = n
        self.rows, self.cols, self.vals = [], [], []

    def add(self, dofs, blocks):
        """dofs (m, k) global indices, blocks (m, k, k)."""
        dofs = np.asarray(dofs).reshape(-1, np.shape(blocks)[-1])
        k = dofs.shape[1]
        self.rows.append(np.repeat(dofs, k, axis=1).ravel())
        self.cols.append(np.tile(dofs, (1, k)).ravel())
        self.vals.append(np.asarray(blocks, dtype=float).ravel())

    def csr(self):
        if not self.vals:
            return sp.csr_matrix((self.n, self.n))
        m = sp.coo_matrix(
            (np.concatenate(self.vals), (np.concatenate(self.rows), np.concatenate(self.cols))),
            shape=(self.n, self.n),
        ).tocsr()
        m.sum_duplicates()
        m.eliminate_zeros()
        return m


def _shaft_blocks(shaft: Shaft):
    """(element DoFs (n, 12), K, M, G housing-frame stacks (n, 12, 12))."""
    if not shaft.elements:
        z = np.zeros((0, 12, 12))
        return np.zeros((0, 12), dtype=int), z, z, z
    els = shaft.elements
    arr = np.array([[e.length, e.outer_diameter, e.inner_diameter, e.material.youngs_modulus,
                     e.material.poisson_ratio, e.material.density, e.material.G] for e in els])
    k, m, g = beam_matrices(arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3], arr[:, 4], arr[:, 5],
                            arr[:, 6], shear=shaft.shear, rotary_inertia=shaft.rotary_inertia)
    k, m, g = (to_housing(x, shaft.axis) for x in (k, m, g))
    nodes = np.array([e.nodes for e in els])
    dofs = np.concatenate([6 * nodes[:, :1] + np.arange(6), 6 * nodes[:, 1:] + np.arange(6)],
                          axis=1)
    return dofs, k, m, g


def _pair_dofs(a, b):
    return np.concatenate([dofs_of(a), dofs_of(b)])


def mass_matrix(model: DriveTrain) -> sp.csr_matrix:
    """Global mass matrix M [kg, kg·m²] (shafts, disks, external inertias)."""
    t = _Triplets(model.n_dof)
    for s in model.shafts:
        dofs, _, m, _ = _shaft_blocks(s)
        t.add(dofs, m)
    for d in model.disks:
        t.add(dofs_of(d.node)[None], disk_mass(d.mass, d.polar_inertia, d.diametral_inertia,
                                               model.axis_of(d.node))[None])
    for i in model.inertias:
        t.add(dofs_of(i.node)[None], polar_inertia_mass(i.polar_inertia,
                                                        model.axis_of(i.node))[None])
    return t.csr()


def _bearing_blocks(model: DriveTrain, attr: str):
    out = []
    for b in model.bearings:
        mat = np.asarray(getattr(b, attr), dtype=float)
        if b.other is None:
            out.append((dofs_of(b.node), mat))
        else:
            p1 = model.nodes[b.node].position
            p2 = model.nodes[b.other].position
            out.append((_pair_dofs(b.node, b.other), link_element(mat, p1, p2, b.point)))
    return out


def _mesh_blocks(model: DriveTrain, attr: str):
    """(DoFs, Σ_r x_r D_rᵀ D_r) per mesh, x = k̄_r (``attr`` "stiffness") or c_r."""
    out = []
    for m in model.meshes:
        if m.slices is None:  # the single-point element, literally k̄ DᵀD
            out.append((_pair_dofs(*m.nodes), getattr(m, attr) * np.outer(m.vector, m.vector)))
            continue
        vec, k, c, _ = m.rows()
        x = k if attr == "stiffness" else c
        out.append((_pair_dofs(*m.nodes), (vec.T * x) @ vec))
    return out


def shaft_stiffness(model: DriveTrain, shaft: Shaft) -> sp.csr_matrix:
    """Stiffness K_s [N/m …] of one shaft's beam elements alone (global DoF numbering)."""
    t = _Triplets(model.n_dof)
    dofs, k, _, _ = _shaft_blocks(shaft)
    t.add(dofs, k)
    return t.csr()


def node_rigid_motions(positions) -> np.ndarray:
    """E (6 n_node × 6) [m, rad]: unit translations along X, Y, Z and unit small rotations
    about the X, Y, Z axes through the housing origin (u = e × p, θ = e at a node at p)."""
    pos = np.asarray(positions, dtype=float).reshape(-1, 3)
    e = np.zeros((pos.shape[0], 6, 6))
    e[:, :3, :3] = np.eye(3)
    e[:, 3:, 3:] = np.eye(3)
    for k in range(3):
        axis = np.zeros(3)
        axis[k] = 1.0
        e[:, :3, 3 + k] = np.cross(axis, pos)
    return e.reshape(-1, 6)


def shaft_damping_factors(model: DriveTrain, shaft: Shaft, mass: sp.spmatrix | None = None
                          ) -> tuple[sp.csr_matrix, sp.csr_matrix, np.ndarray]:
    """Sparse and low-rank parts of one shaft's internal damping, C_s = S + U W Uᵀ.

    S = β_s K_s + α_s M_s (sparse), U = M_s R (n_dof × 6, sparse), W = −α_s (Rᵀ M_s R)⁻¹
    (6 × 6) with R the shaft's rigid motions (see :func:`shaft_damping`); U, W empty when
    α_s = 0. ``mass``: the assembled M (assembled when not given) [SI].
    """
    n = model.n_dof
    c = sp.csr_matrix((n, n))
    if shaft.stiffness_damping:
        c = c + shaft.stiffness_damping * shaft_stiffness(model, shaft)
    if not shaft.mass_damping:
        return sp.csr_matrix(c), sp.csr_matrix((n, 0)), np.zeros((0, 0))
    nodes = [i for i, nd in enumerate(model.nodes) if nd.shaft == shaft.name]
    idx = (6 * np.asarray(nodes)[:, None] + np.arange(6)).ravel()
    select = sp.csr_matrix((np.ones(idx.size), (idx, idx)), shape=(n, n))
    m_s = select @ sp.csr_matrix(mass_matrix(model) if mass is None else mass) @ select
    r = np.zeros((n, 6))
    r[idx] = node_rigid_motions([model.nodes[i].position for i in nodes])
    u = sp.csr_matrix(m_s @ r)
    w = -shaft.mass_damping * np.linalg.inv(r.T @ (m_s @ r))
    return sp.csr_matrix(c + shaft.mass_damping * m_s), u, 0.5 * (w + w.T)


def shaft_damping(model: DriveTrain, shaft: Shaft, mass: sp.spmatrix | None = None
                  ) -> sp.csr_matrix:
    """Internal damping of one shaft, C_s = β_s K_s + α_s M̃_s [N·s/m …] (global numbering).

    K_s is the stiffness of the shaft's beam elements; M̃_s = M_s − M_s R (Rᵀ M_s R)⁻¹ Rᵀ M_s
    is the mass of the shaft (elements, disks, inertias on its nodes: M couples no two shafts)
    with its six rigid motions R removed, so α_s M̃_s damps the velocity relative to the
    shaft's own mean rigid motion (Rayleigh's α M made internal). Both vanish on rigid
    motions of the shaft: C_s R = 0. ``mass``: the assembled M (assembled when not given).
    M̃_s is dense over the shaft's DoFs; :func:`shaft_damping_factors` gives it as sparse plus
    rank 6 for sparse solvers.
    """
    c, u, w = shaft_damping_factors(model, shaft, mass)
    return sp.csr_matrix(c + u @ sp.csr_matrix(w) @ u.T) if w.size else c


def damping_factors(model: DriveTrain, mass: sp.spmatrix | None = None
                    ) -> tuple[sp.csr_matrix, sp.csr_matrix, np.ndarray] | None:
    """The physical damping (:func:`damping_matrix` without Rayleigh terms) as C = S + U W Uᵀ,
    S sparse, U (n_dof × 6 n_shaft) sparse, W block diagonal; None when no shaft has
    relative-mass damping (then C is sparse as it is)."""
    if not any(s.mass_damping for s in model.shafts):
        return None
    parts = [shaft_damping_factors(model, s, mass) for s in model.shafts
             if s.stiffness_damping or s.mass_damping]
    t = _Triplets(model.n_dof)
    for dofs, mat in _bearing_blocks(model, "damping") + _mesh_blocks(model, "damping"):
        t.add(dofs[None], mat[None])
    sparse = t.csr() + sum((p[0] for p in parts), sp.csr_matrix((model.n_dof, model.n_dof)))
    u = sp.hstack([p[1] for p in parts]).tocsr()
    w = np.zeros((u.shape[1], u.shape[1]))
    k = 0
    for p in parts:
        w[k:k + p[2].shape[0], k:k + p[2].shape[0]] = p[2]
        k += p[2].shape[0]
    return sp.csr_matrix(sparse), u, w


def stiffness_matrix(model: DriveTrain, include_meshes: bool = True) -> sp.csr_matrix:
    """Global mean stiffness K̄ [N/m …]: shafts, bearings/couplings and k̄ DᵀD of each mesh."""
    t = _Triplets(model.n_dof)
    for s in model.shafts:
        dofs, k, _, _ = _shaft_blocks(s)
        t.add(dofs, k)
    blocks = _bearing_blocks(model, "stiffness")
    if include_meshes:
        blocks += _mesh_blocks(model, "stiffness")
    for dofs, mat in blocks:
        t.add(dofs[None], mat[None])
    return t.csr()


def damping_matrix(
    model: DriveTrain,
    rayleigh_mass: float = 0.0,
    rayleigh_stiffness: float = 0.0,
    mass: sp.spmatrix | None = None,
    stiffness: sp.spmatrix | None = None,
) -> sp.csr_matrix:
    """Global viscous damping C = Σ_s C_s + bearing damping + Σ c_m DᵀD (+ α M + β K̄)
    [N·s/m …].

    The first three terms are the physical damping of the drive train: each shaft's C_s
    (:func:`shaft_damping`) and c_m DᵀD are internal (C r = 0 for every rigid motion r of the
    unsupported train), the bearing damping acts through the bearings and is part of the
    bearing loads (:func:`pipeline.fem.static.bearing_load_operators`). The optional Rayleigh
    terms are for library use only: α M acts on the inertial ground, and the bearing share
    β K_B of β K̄ is not in the bearing load operator (the stages express a Rayleigh β through
    :func:`pipeline.fem.damping.with_group_damping` instead).

    Parameters
    ----------
    rayleigh_mass : α [1/s]
    rayleigh_stiffness : β [s] (multiplies the full mean stiffness K̄, meshes included)
    mass, stiffness : already assembled M and K̄ (assembled here when needed and not given)
    """
    t = _Triplets(model.n_dof)
    for dofs, mat in _bearing_blocks(model, "damping") + _mesh_blocks(model, "damping"):
        t.add(dofs[None], mat[None])
    c = t.csr()
    for s in model.shafts:
        if s.stiffness_damping or s.mass_damping:
            c = c + shaft_damping(model, s, mass)
    if rayleigh_mass:
        c = c + rayleigh_mass * (mass_matrix(model) if mass is None else mass)
    if rayleigh_stiffness:
        c = c + rayleigh_stiffness * (stiffness_matrix(model) if stiffness is None else stiffness)
    return sp.csr_matrix(c)


def gyroscopic_matrices(model: DriveTrain) -> dict[str, sp.csr_matrix]:
    """Gyroscopic matrix per unit spin speed of each shaft [kg·m²], keyed by shaft name.

    Shaft s spins at Ω_s [rad/s] about its axis vector; C(Ω) = C + Σ_s Ω_s G_s. Includes the
    shaft's beam elements and the disks on its nodes (external inertias are torsional only).
    """
    out = {}
    for s in model.shafts:
        t = _Triplets(model.n_dof)
        dofs, _, _, g = _shaft_blocks(s)
        t.add(dofs, g)
        for d in model.disks:
            if model.nodes[d.node].shaft == s.name:
                t.add(dofs_of(d.node)[None], disk_gyroscopic(d.polar_inertia, s.axis)[None])
        out[s.name] = t.csr()
    return out


def mesh_rows(model: DriveTrain) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per mesh row (see the module docstring): (mesh index (R,), k̄_r (R,) [N/m],
    e_r (R,) [m] the initial separation of the row, λ_r (R,) [1] its torsional lever over the
    mesh point's)."""
    owner, k, gap, lever = [], [], [], []
    for i, m in enumerate(model.meshes):
        _, kr, _, er = m.rows()
        owner.append(np.full(kr.size, i))
        k.append(kr)
        gap.append(er)
        lever.append(np.ones(1) if m.slices is None else m.slices.levers)
    if not owner:
        return np.zeros(0, int), np.zeros(0), np.zeros(0), np.zeros(0)
    return (np.concatenate(owner), np.concatenate(k), np.concatenate(gap),
            np.concatenate(lever))


def sum_rows_by_mesh(values, row_mesh: np.ndarray | None, axis: int = -1) -> np.ndarray:
    """Sum per-row quantities (strain energies, forces) over the rows of each mesh along
    ``axis``; ``row_mesh`` None (one row per mesh) returns them unchanged."""
    x = np.asarray(values)
    if row_mesh is None:
        return x
    owner = np.asarray(row_mesh, int)
    if np.array_equal(owner, np.arange(x.shape[axis])):
        return x
    x = np.moveaxis(x, axis, -1)
    out = np.zeros(x.shape[:-1] + (int(owner.max()) + 1,), dtype=x.dtype)
    for r, m in enumerate(owner):
        out[..., m] += x[..., r]
    return np.moveaxis(out, -1, axis)


def mesh_vectors(model: DriveTrain) -> sp.csr_matrix:
    """Mesh-row vectors as a sparse (n_row × n_dof) matrix: δ_r = D_r q [m] (one row per
    single-point mesh, one per slice of a distributed mesh, in mesh order)."""
    rows, cols, vals = [], [], []
    r0 = 0
    for m in model.meshes:
        vec = m.rows()[0]
        dofs = _pair_dofs(*m.nodes)
        for v in vec:
            rows.append(np.full(12, r0))
            cols.append(dofs)
            vals.append(np.asarray(v, float))
            r0 += 1
    if not rows:
        return sp.csr_matrix((0, model.n_dof))
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(r0, model.n_dof))



@dataclass(frozen=True, eq=False)
class SystemMatrices:
    """Assembled model: M, K̄, C, G per shaft (keyed by shaft name), mesh-row vectors D (rows
    in ``mesh_names`` order, several per distributed mesh), mean stiffness of each row k̄_r
    [N/m], DoF table, and the names of the meshes and bearings in model order.

    row_mesh : mesh index of each row (None: one row per mesh, the identity)
    row_gap : initial separation e_r of each row [m] (None: zeros)
    row_lever : torsional lever of each row over that of its mesh point, λ_r [1] (None: ones;
        ≠ 1 only for the slices of a bevel mesh)
    damping_low_rank : C as (S, U, W) with C = S + U W Uᵀ (:func:`damping_factors`) when
        relative-mass damping makes C dense over a shaft, for sparse solvers (which check it
        against C before use); None otherwise
    """

    mass: sp.csr_matrix
    stiffness: sp.csr_matrix
    damping: sp.csr_matrix
    gyroscopic: dict[str, sp.csr_matrix]
    mesh_vectors: sp.csr_matrix
    mesh_stiffness: np.ndarray
    dofs: DofTable
    mesh_names: tuple[str, ...] = ()
    bearing_names: tuple[str, ...] = ()
    damping_low_rank: tuple | None = None
    row_mesh: np.ndarray | None = None
    row_gap: np.ndarray | None = None
    row_lever: np.ndarray | None = None

    def damping_at(self, speeds: dict[str, float]) -> sp.csr_matrix:
        """C(Ω) = C + Σ_s Ω_s G_s for shaft speeds ``speeds`` [rad/s] about the shaft axes."""
        out = self.damping.copy()
        for name, omega in speeds.items():
            out = out + float(omega) * self.gyroscopic[name]
        return sp.csr_matrix(out)


def assemble(
    model: DriveTrain, rayleigh_mass: float = 0.0, rayleigh_stiffness: float = 0.0
) -> SystemMatrices:
    """Assemble every matrix of ``model`` (see the module docstring; α [1/s], β [s])."""
    m = mass_matrix(model)
    k = stiffness_matrix(model)
    c = damping_matrix(model, rayleigh_mass, rayleigh_stiffness, m, k)
    low_rank = None if rayleigh_mass or rayleigh_stiffness else damping_factors(model, m)
    owner, k_rows, gaps, levers = mesh_rows(model)
    return SystemMatrices(
        mass=m,
        stiffness=k,
        damping=c,
        gyroscopic=gyroscopic_matrices(model),
        mesh_vectors=mesh_vectors(model),
        mesh_stiffness=k_rows,
        dofs=dof_table(model),
        mesh_names=tuple(me.name for me in model.meshes),
        bearing_names=tuple(b.name for b in model.bearings),
        damping_low_rank=low_rank,
        row_mesh=owner,
        row_gap=gaps,
        row_lever=levers,
    )
