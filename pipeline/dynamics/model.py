"""Inputs shared by every dynamic-response solver: the linear system, the mesh excitations,
the output operators and the modal reduction of the mean system.

Equation (docs/equations.md §1, §2)::

    M q̈ + C(Ω) q̇ + (K̄ + Σ_m δk_m(t) D_mᵀ D_m) q = Σ_m k_m(t) δ_s,m(t) D_mᵀ

(m runs over the mesh rows: one per single-point mesh, one per slice of a mesh distributed
over the face width, :mod:`pipeline.fem.distributed_mesh`; the rows of one mesh share its mesh
frequency, i.e. one lattice dimension, ``MeshExcitation.dimension``), with
k_m(t) = Re Σ_n K_{m,n} e^{i n ω_m t}, δ_s,m(t) = Re Σ_n S_{m,n} e^{i n ω_m t} (one-sided
complex peak amplitudes by mesh order n ≥ 0, K_{m,0} = k̄_m), δk_m = k_m − k̄_m, ω_m = 2π fe_m,
t = 0 at pinion angle 0.

Conventions
-----------
* Line amplitudes are one-sided complex peak amplitudes: x(t) = Re Σ_l X_l e^{i 2π f_l t},
  f_l ≥ 0, the 0 Hz line being the mean (docs/conventions.md §2).
* The rigid kinematic mode(s) (null space of K̄) are removed by projection: every response is
  M-orthogonal to them (the mean spin of the train is zero), never by a ground spring
  (docs/frames.md §5, docs/equations.md §2).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from pipeline.fem.static import null_space, solve_static
from pipeline.registry import COMPONENTS

if TYPE_CHECKING:
    from pipeline.modal.eigen import ModalBasis

__all__ = [
    "LinearSystem", "MeshExcitation", "ModalReduction", "OutputOperator", "bearing_output",
    "clocked", "displacement_output", "distribute", "linear_system", "mesh_damping_force",
    "mesh_excitations", "mesh_frequencies", "modal_reduction", "output_stack", "row_dimensions",
    "static_pinv",
]


@dataclass(frozen=True, eq=False)
class LinearSystem:
    """Mean linear system (the fields of :class:`pipeline.fem.SystemMatrices` the solvers read;
    a ``SystemMatrices`` can be passed wherever a ``LinearSystem`` is expected).

    mass : M (n × n) [kg, kg·m²]
    stiffness : K̄ (n × n), mean mesh stiffnesses included [N/m, N·m/rad]
    damping : C (n × n) viscous damping, speed independent part [N·s/m …]
    gyroscopic : G_s per unit spin speed of shaft s [kg·m²]; C(Ω) = C + Σ_s Ω_s G_s
    mesh_vectors : D (n_row × n) [1, m]; δ_r = D_r q [m], one row per mesh or per slice
    mesh_stiffness : k̄_r (n_row,) [N/m]
    """

    mass: sp.csr_matrix
    stiffness: sp.csr_matrix
    damping: sp.csr_matrix
    mesh_vectors: sp.csr_matrix
    mesh_stiffness: np.ndarray
    gyroscopic: Mapping[str, sp.csr_matrix] = field(default_factory=dict)


def linear_system(mass, stiffness, damping=None, mesh_vectors=None, mesh_stiffness=None,
                  gyroscopic=None) -> LinearSystem:
    """Build a :class:`LinearSystem` from dense or sparse arrays (units as in the class).

    ``mesh_vectors`` (n_mesh × n) and ``mesh_stiffness`` (n_mesh,) are required for a geared
    system; ``stiffness`` must already hold Σ k̄_m D_mᵀ D_m.
    """
    m = sp.csr_matrix(np.atleast_2d(mass) if not sp.issparse(mass) else mass, dtype=float)
    k = sp.csr_matrix(np.atleast_2d(stiffness) if not sp.issparse(stiffness) else stiffness,
                      dtype=float)
    n = m.shape[0]
    c = sp.csr_matrix((n, n)) if damping is None else sp.csr_matrix(
        np.atleast_2d(damping) if not sp.issparse(damping) else damping, dtype=float)
    d = sp.csr_matrix((0, n)) if mesh_vectors is None else sp.csr_matrix(
        np.atleast_2d(mesh_vectors) if not sp.issparse(mesh_vectors) else mesh_vectors,
        dtype=float)
    km = np.zeros(0) if mesh_stiffness is None else np.atleast_1d(
        np.asarray(mesh_stiffness, float))
    g = {name: sp.csr_matrix(v, dtype=float) for name, v in (gyroscopic or {}).items()}
    return LinearSystem(m, k, c, d, km, g)


@dataclass(frozen=True, eq=False)
class MeshExcitation:
    """Excitation of one mesh (docs/equations.md §1, docs/excitation.md §4).

    vector : D_m (n_dof,) [1, m] (the system's mesh-vector row)
    stiffness_lines : K_{m,n}, n = 0…N_k, one-sided complex peak lines of the tangent mesh
        stiffness by mesh order [N/m]; K_{m,0} = k̄_m (real) must equal the mean stiffness in K̄
    ste_lines : S_{m,n}, n = 0…N_s, one-sided complex peak lines of the loaded STE [m]
    mean_load : W_m, mean transmitted load along the STE direction [N]; None takes the mean of
        k_m(t) δ_s,m(t) (= W exactly for synthetic stiffness, δ_s = W/k); used only for the mean
        of the reported mesh force and for ``static_load``
    name : label
    frequency_per_rpm : mesh frequency per input-shaft speed, fe_m / n_in [Hz/rpm]
        (:func:`pipeline.fem.static.mesh_frequency_per_rpm`); optional, see
        :func:`mesh_frequencies`
    mesh_periods : P, mesh periods spanned by the lines [1]: line i sits at the mesh order i/P,
        i.e. at the shaft order i of the shaft ``shaft`` turning once in P mesh periods
        (P = z₁ for a stiffness-stage signal over one pinion revolution: pitch errors, runout;
        default 1: lines by whole mesh order)
    shaft : name of that shaft (meshes naming the same shaft share its lattice dimension);
        None: a dimension of its own when P > 1
    damping : mesh damping c_m [N·s/m] (the c_m DᵀD term of the system's C); used for the
        viscous part c_m D q̇ of the reported mesh force (:func:`mesh_damping_force`)
    dimension : mesh lattice dimension (index of the mesh frequency) of this row; None = its
        own index in the list (one row per mesh). The slices of a distributed mesh are rows
        with the same dimension (and the same ``mesh_periods`` and ``shaft``): their lines are
        orders of the same mesh frequency
    """

    vector: np.ndarray
    stiffness_lines: np.ndarray
    ste_lines: np.ndarray
    mean_load: float | None = None
    name: str = ""
    frequency_per_rpm: float | None = None
    mesh_periods: int = 1
    shaft: str | None = None
    damping: float = 0.0
    dimension: int | None = None

    def __post_init__(self):
        v = self.vector.toarray().ravel() if sp.issparse(self.vector) else self.vector
        object.__setattr__(self, "vector", np.asarray(v, dtype=float).ravel())
        k = np.atleast_1d(np.asarray(self.stiffness_lines, dtype=complex))
        s = np.atleast_1d(np.asarray(self.ste_lines, dtype=complex))
        if k.size == 0 or s.size == 0:
            raise ValueError("stiffness_lines and ste_lines need at least the mean (order 0)")
        if abs(k[0].imag) > 1e-12 * abs(k[0]) or k[0].real <= 0:
            raise ValueError(f"mean mesh stiffness K_0 must be real and > 0, got {k[0]}")
        if abs(s[0].imag) > 1e-12 * max(abs(s[0]), 1e-300):
            raise ValueError(f"mean STE S_0 must be real, got {s[0]}")
        object.__setattr__(self, "stiffness_lines", k)
        object.__setattr__(self, "ste_lines", s)
        if int(self.mesh_periods) != self.mesh_periods or self.mesh_periods < 1:
            raise ValueError(f"mesh_periods must be a positive integer, got {self.mesh_periods}")
        object.__setattr__(self, "mesh_periods", int(self.mesh_periods))

    @property
    def orders(self) -> np.ndarray:
        """Mesh order of each stiffness line, i / P [1]."""
        return np.arange(self.stiffness_lines.size) / self.mesh_periods

    def whole_order_lines(self, lines: np.ndarray | None = None) -> np.ndarray:
        """The lines at whole mesh orders n = 0, 1, … (index n·P) of ``lines`` (default the
        stiffness lines)."""
        x = self.stiffness_lines if lines is None else np.asarray(lines, complex)
        return x[::self.mesh_periods]

    @property
    def mean_stiffness(self) -> float:
        """k̄_m [N/m]."""
        return float(self.stiffness_lines[0].real)

    def load(self) -> float:
        """W_m [N]: ``mean_load`` or the mean of k_m(t) δ_s,m(t)."""
        if self.mean_load is not None:
            return float(self.mean_load)
        k, s = self.stiffness_lines, self.ste_lines
        n = min(k.size, s.size)
        return float((k[0] * s[0]).real + 0.5 * np.sum(k[1:n] * np.conj(s[1:n])).real)


def mesh_damping_force(meshes: Sequence[MeshExcitation], frequencies: np.ndarray,
                       dte: np.ndarray) -> np.ndarray:
    """Lines of the viscous mesh force c_r D_r q̇ = c_r iω_l Y_{r,l} [N] of every mesh row from
    the DTE lines ``dte`` (n_speed, n_row, n_line) [m] at line frequencies ``frequencies``
    (n_speed, n_line) [Hz] (exact for line spectra: the time derivative of Re Y e^{iωt} is
    Re iωY e^{iωt})."""
    c = np.array([float(me.damping) for me in meshes])
    omega = 2.0 * np.pi * np.asarray(frequencies, float)
    return 1j * omega[:, None, :] * c[None, :, None] * dte


def clocked(mesh: MeshExcitation, angle: float, teeth: int) -> MeshExcitation:
    """``mesh`` with its pinion clocked by ``angle`` [rad of pinion rotation]: the pinion angle
    at t = 0 is θ₁(0) = ``angle`` instead of 0 (``teeth`` = z₁ of the pinion).

    The lines are functions of the pinion angle, x(θ₁) = Re Σ_i X_i e^{i (i/P) z₁ θ₁}; with
    θ₁(t) = angle + Ω₁t the time lines become X_i e^{+i (i/P) z₁ angle}: e^{i n z₁ angle} on
    mesh order n and e^{i j angle} on pinion shaft order j (P = z₁). Stiffness and STE turn
    together, so the mean load W and the mean stiffness are unchanged.
    """
    i = np.arange(max(mesh.stiffness_lines.size, mesh.ste_lines.size))
    phase = np.exp(1j * i * teeth * float(angle) / mesh.mesh_periods)
    return dataclasses.replace(mesh,
                               stiffness_lines=mesh.stiffness_lines
                               * phase[:mesh.stiffness_lines.size],
                               ste_lines=mesh.ste_lines * phase[:mesh.ste_lines.size])


def row_dimensions(meshes: Sequence[MeshExcitation]) -> np.ndarray:
    """Lattice dimension of every row (n_row,) int: ``dimension``, or the row index when no
    row gives one. ValueError unless the dimensions are 0…L−1, each used by some row."""
    given = [me.dimension for me in meshes]
    if all(d is None for d in given):
        return np.arange(len(meshes))
    if any(d is None for d in given):
        raise ValueError("give a lattice dimension for every mesh row or for none")
    dims = np.array(given, int)
    if dims.size and set(dims.tolist()) != set(range(int(dims.max()) + 1)):
        raise ValueError(f"lattice dimensions {sorted(set(dims.tolist()))} of the mesh rows "
                         "must be 0, 1, …, L−1, each used")
    return dims


def mesh_frequencies(meshes: Sequence[MeshExcitation], speeds_rpm) -> np.ndarray:
    """Mesh frequencies fe_d = frequency_per_rpm × n_in [Hz], (n_speed, n_dimension), for
    input speeds ``speeds_rpm`` [rpm], one column per lattice dimension (from its first row):
    the rows' fe/n (:func:`pipeline.fem.static.mesh_frequency_per_rpm`) expanded to the
    solvers' ``mesh_frequencies`` argument; ValueError if a row has no ``frequency_per_rpm``
    or rows of one dimension disagree."""
    dims = row_dimensions(meshes)
    per = np.zeros(int(dims.max()) + 1 if dims.size else 0)
    for me, d in zip(meshes, dims, strict=True):
        if me.frequency_per_rpm is None or me.frequency_per_rpm <= 0:
            raise ValueError(f"mesh {me.name!r} has no positive frequency_per_rpm")
        if per[d] and abs(per[d] - me.frequency_per_rpm) > 1e-12 * per[d]:
            raise ValueError(f"mesh row {me.name!r}: frequency_per_rpm differs from the other "
                             f"rows of lattice dimension {d}")
        per[d] = float(me.frequency_per_rpm)
    return np.atleast_1d(np.asarray(speeds_rpm, float))[:, None] * per[None]


def mesh_excitations(system, stiffness_lines: Sequence, ste_lines: Sequence,
                     mean_loads: Sequence | None = None,
                     names: Sequence[str] | None = None,
                     frequency_per_rpm: Sequence[float] | None = None) -> list[MeshExcitation]:
    """One :class:`MeshExcitation` per mesh row of ``system.mesh_vectors`` from the lines of
    each *mesh* by whole mesh order (lines [N/m], [m]; loads [N]; mesh frequency per input
    speed [Hz/rpm]), shared out to the rows of distributed meshes by :func:`distribute`."""
    n_mesh = _mesh_count(system)
    vectors = sp.csr_matrix(system.mesh_vectors)
    first = _first_rows(system)
    meshes = [MeshExcitation(vectors[first[m]].toarray().ravel(),
                             np.array(stiffness_lines[m], dtype=complex),
                             np.array(ste_lines[m], dtype=complex),
                             None if mean_loads is None else mean_loads[m],
                             names[m] if names is not None else str(m),
                             None if frequency_per_rpm is None else float(frequency_per_rpm[m]))
              for m in range(n_mesh)]
    return distribute(system, meshes)


def _mesh_count(system) -> int:
    owner = getattr(system, "row_mesh", None)
    if owner is None:
        return sp.csr_matrix(system.mesh_vectors).shape[0]
    return int(np.max(owner)) + 1 if len(owner) else 0


def _first_rows(system) -> np.ndarray:
    owner = getattr(system, "row_mesh", None)
    if owner is None:
        return np.arange(sp.csr_matrix(system.mesh_vectors).shape[0])
    owner = np.asarray(owner, int)
    return np.array([int(np.flatnonzero(owner == m)[0]) for m in range(_mesh_count(system))],
                    int)


def distribute(system, meshes: Sequence[MeshExcitation],
               contact: Mapping[int, tuple] | None = None) -> list[MeshExcitation]:
    """The mesh rows of ``system.mesh_vectors`` from one :class:`MeshExcitation` per *mesh*
    (``meshes``, in mesh order; their lines may span several mesh periods, be clocked, carry
    the mesh damping c_m).

    Without ``system.row_mesh`` (or with one row per mesh) row m is mesh m, returned
    unchanged. A mesh distributed over the face width (rows r of mesh m, ``system.row_mesh``,
    :mod:`pipeline.fem.distributed_mesh`) shares its lines out to the rows with the stiffness
    share s_r = k̄_r / K_{m,0} and the lever ratio λ_r (``system.row_lever``): K_r = s_r K_m
    (every line i, whole mesh or shaft order), S_r = λ_r S_m + e_r at the mean (the row's
    initial separation ``system.row_gap``), S_r = λ_r S_m at i ≥ 1, c_r = s_r c_m,
    W_r = s_r λ_r W_m (W_m given or the mean of k_m δ_s,m, without the separations), all on
    mesh dimension m with the mesh's ``mesh_periods``, ``shaft`` and frequency: uniform
    shares. A mesh m in ``contact`` gives its rows their own lines instead, ``contact[m]`` =
    (K (R, N), S (R, N), W (R,)) in the mesh's line indexing (from the tooth contact's face
    distribution, :mod:`pipeline.excitation.face`: helix phase, lead terms, misalignment),
    used as they are (no lever, no ``row_gap``: the separations are in S), with
    c_r = (K_{r,0}/K_{m,0}) c_m; K_{r,0} must be the row's k̄_r.
    """
    d = sp.csr_matrix(system.mesh_vectors)
    owner = getattr(system, "row_mesh", None)
    n_mesh = _mesh_count(system)
    if len(meshes) != n_mesh:
        raise ValueError(f"{len(meshes)} mesh excitation(s) for {n_mesh} mesh(es)")
    if owner is None or np.array_equal(owner, np.arange(d.shape[0])):
        return list(meshes)
    owner = np.asarray(owner, int)
    gaps = getattr(system, "row_gap", None)
    gaps = np.zeros(d.shape[0]) if gaps is None else np.asarray(gaps, float)
    levers = getattr(system, "row_lever", None)
    levers = np.ones(d.shape[0]) if levers is None else np.asarray(levers, float)
    kbar = np.asarray(system.mesh_stiffness, float)
    out = []
    for m, me in enumerate(meshes):
        k, s = me.stiffness_lines, me.ste_lines
        rows = np.flatnonzero(owner == m)
        if contact is not None and m in contact:
            out.extend(_contact_rows(me, d, rows, kbar, contact[m], m))
            continue
        w_mesh = me.load()
        for j, r in enumerate(rows):
            w = kbar[r] / k[0].real
            sr = levers[r] * s
            sr[0] = sr[0] + gaps[r]
            out.append(dataclasses.replace(
                me, vector=d[r].toarray().ravel(), stiffness_lines=w * k, ste_lines=sr,
                mean_load=w * levers[r] * w_mesh,
                name=f"{me.name}[{j}]" if rows.size > 1 else me.name,
                damping=w * float(me.damping), dimension=m))
    return out


def _contact_rows(me: MeshExcitation, d, rows, kbar, lines, m) -> list[MeshExcitation]:
    """The rows of mesh ``m`` with their own lines (see :func:`distribute`)."""
    k_rows, s_rows, loads = (np.asarray(x) for x in lines)
    if k_rows.shape[0] != rows.size or s_rows.shape[0] != rows.size or loads.size != rows.size:
        raise ValueError(f"mesh {me.name!r}: row lines for {k_rows.shape[0]} rows, the system "
                         f"has {rows.size}")
    out = []
    for j, r in enumerate(rows):
        if abs(k_rows[j, 0].real - kbar[r]) > 1e-9 * kbar[r]:
            raise ValueError(f"mesh {me.name!r} row {j}: mean line {k_rows[j, 0].real} N/m "
                             f"differs from the row stiffness {kbar[r]} N/m of the system")
        out.append(dataclasses.replace(
            me, vector=d[r].toarray().ravel(), stiffness_lines=k_rows[j], ste_lines=s_rows[j],
            mean_load=float(loads[j]), name=f"{me.name}[{j}]",
            damping=kbar[r] / me.mean_stiffness * float(me.damping), dimension=m))
    return out


@dataclass(frozen=True, eq=False)
class OutputOperator:
    """A requested output y = A q + B q̇ (rows of a block; line amplitudes Y = (A + iωB) X).

    name : label
    displacement : A (n_row × n_dof), sparse [output unit per m or rad]
    velocity : B (n_row × n_dof) or None [output unit per m/s or rad/s]
    labels : row labels (optional)
    unit : output unit (documentation only)
    """

    name: str
    displacement: sp.csr_matrix
    velocity: sp.csr_matrix | None = None
    labels: tuple[str, ...] = ()
    unit: str = ""

    def __post_init__(self):
        object.__setattr__(self, "displacement", sp.csr_matrix(self.displacement, dtype=float))
        if self.velocity is not None:
            v = sp.csr_matrix(self.velocity, dtype=float)
            if v.shape != self.displacement.shape:
                raise ValueError(f"output {self.name!r}: B shape {v.shape} differs from A "
                                 f"shape {self.displacement.shape}")
            object.__setattr__(self, "velocity", v if v.nnz else None)

    @property
    def n_rows(self) -> int:
        return self.displacement.shape[0]


def displacement_output(name: str, dofs: Sequence[int], n_dof: int,
                        labels: Sequence[str] = ()) -> OutputOperator:
    """Nodal displacements q[dofs] [m, rad] as an :class:`OutputOperator`."""
    dofs = np.asarray(dofs, dtype=int)
    a = sp.csr_matrix((np.ones(dofs.size), (np.arange(dofs.size), dofs)),
                      shape=(dofs.size, n_dof))
    return OutputOperator(name, a, None, tuple(labels), "m or rad")


def bearing_output(name: str, dofs: Sequence[int], stiffness: np.ndarray, n_dof: int,
                   damping: np.ndarray | None = None, transform: np.ndarray | None = None,
                   labels: Sequence[str] = COMPONENTS
                   ) -> OutputOperator:
    """Bearing load F_B = K_B T q_B + C_B T q̇_B [N, N·m] (docs/equations.md §6, eq. 11).

    dofs : the DoFs q_B the bearing connects (6 to ground; 12 between two nodes)
    stiffness : K_B (6 × 6) in the housing frame [N/m, N·m/rad, …]
    damping : C_B (6 × 6) [N·s/m …] or None
    transform : T (6 × len(dofs)) giving the bearing deformation from q_B (identity for a
        bearing to ground; :func:`pipeline.fem.bearing.link_transform` between nodes)
    """
    dofs = np.asarray(dofs, dtype=int)
    t = np.eye(6) if transform is None else np.asarray(transform, float)
    if t.shape != (6, dofs.size):
        raise ValueError(f"transform must be 6 × {dofs.size}, got {t.shape}")

    def block(mat):
        b = np.asarray(mat, float) @ t
        rows = np.repeat(np.arange(6), dofs.size)
        return sp.csr_matrix((b.ravel(), (rows, np.tile(dofs, 6))), shape=(6, n_dof))

    return OutputOperator(name, block(stiffness), None if damping is None else block(damping),
                          tuple(labels), "N or N·m")


def output_stack(outputs: Sequence[OutputOperator],
                 n_dof: int) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """The output operators stacked row-wise: displacement part A (n_out, n_dof) and velocity
    part B (n_out, n_dof), so that the outputs are y = A q + B q̇ [output units]. An output
    without a velocity part contributes zero rows to B; no outputs give (0, n_dof) matrices."""
    a = sp.vstack([o.displacement for o in outputs] or [sp.csr_matrix((0, n_dof))]).tocsr()
    b = sp.vstack([o.velocity if o.velocity is not None else sp.csr_matrix(o.displacement.shape)
                   for o in outputs] or [sp.csr_matrix((0, n_dof))]).tocsr()
    return a, b


def static_pinv(system, rhs: np.ndarray, rigid: np.ndarray | None = None) -> np.ndarray:
    """K̄⁺ rhs of the mean system [m, rad]: :func:`pipeline.fem.static.solve_static` with the
    system's mass matrix, so M-orthogonal to the rigid modes, (M N)ᵀ q = 0 (docs/solvers.md
    §2.4). ``rigid``: Euclid-orthonormal rigid-mode basis N (None: the null space of K̄,
    count unchecked, so a grounded system has none).

    rhs (n,) or (n, k) [N, N·m] must do no work on the rigid modes (Nᵀ rhs = 0 to 1e-8
    relative), else ValueError: such a load drives the free kinematic motion.
    """
    k = system.stiffness
    return solve_static(k, rhs, basis=null_space(k) if rigid is None else rigid,
                        mass=system.mass)


@dataclass(frozen=True, eq=False)
class ModalReduction:
    """The mean system projected on a modal basis: the elastic modes of K̄, M (rigid modes
    removed) and the solver inputs projected on them, docs/solvers.md §3. The modes themselves
    (the eigen-solution, with its rigid-mode report and residual) are a
    :class:`pipeline.modal.eigen.ModalBasis`; this is what the dynamic solvers read.

    shapes : Φ (n_dof × m), mass-normalised (Φᵀ M Φ = I) [1/√kg …]
    frequencies : f_j (m,) [Hz], elastic modes only
    damping_ratios : ζ_j (m,) [1] (diagonal modal damping), used when ``damping_matrix`` is None
    damping_matrix : Φᵀ C Φ (m × m) [1/s] when the projected physical damping is not diagonal
        (kept dense), else None
    gyroscopic : Φᵀ G_s Φ (m × m) per shaft [1] (per unit spin speed, rad/s)
    mesh_modal : b = Φᵀ D_mᵀ (m × n_mesh) [1/√kg …]
    residual : static residual flexibility K̄⁺Dᵀ − Σ_kept φ_j b_jᵀ/ω_j² (n_dof × n_mesh) [m/N]
        (zeros when the correction is switched off)
    rigid : rigid-mode basis (n_dof × r)
    energy_ratio : mesh strain-energy ratio ρ_j,m = k̄_m b_jm² / ω_j² (m × n_mesh) [1]
    """

    shapes: np.ndarray
    frequencies: np.ndarray
    damping_ratios: np.ndarray
    damping_matrix: np.ndarray | None
    gyroscopic: Mapping[str, np.ndarray]
    mesh_modal: np.ndarray
    residual: np.ndarray
    rigid: np.ndarray
    energy_ratio: np.ndarray

    @property
    def omega(self) -> np.ndarray:
        """ω_j = 2π f_j [rad/s]."""
        return 2.0 * np.pi * self.frequencies

    @property
    def n_modes(self) -> int:
        return self.frequencies.size


def modal_reduction(system, n_modes: int | None = None, max_frequency: float | None = None,
                    damping_ratio: float | np.ndarray | None = None, residual: bool = True,
                    dense_limit: int = 3000, eigen: ModalBasis | None = None) -> ModalReduction:
    """The mean system (K̄, M) reduced on its modes, with the static residual correction
    (docs/solvers.md §3).

    Parameters
    ----------
    system : :class:`LinearSystem` or :class:`pipeline.fem.SystemMatrices`
    n_modes : elastic modes kept (lowest first); None: all below ``max_frequency``
    max_frequency : keep modes with f_j ≤ this [Hz]; None with ``n_modes`` None keeps all modes.
        Rule (docs/solvers.md §3): ≥ 1.5–2 × (highest harmonic × fe_max), with the residual
        correction
    damping_ratio : modal ratio ζ (scalar or per kept mode) [1]; None projects
        ``system.damping`` (diagonal when its off-diagonal part is below 1e-8 of the diagonal,
        else kept dense)
    residual : add the static residual flexibility of the truncated modes at the meshes
    dense_limit : dense generalised eigensolver up to this size, sparse shift-invert above
        (only without ``eigen``)
    eigen : modes already solved on these matrices, e.g. the basis stage's (a
        :class:`pipeline.modal.eigen.ModalBasis`, the one modal basis type: ``frequencies``
        [Hz], mass-normalised ``shapes``); they are kept up to ``max_frequency`` / ``n_modes``
        and projected, and no eigenproblem is solved. The pipeline always passes them.

    Without ``eigen`` the modes are solved here (dense ``scipy.linalg.eigh`` or sparse
    shift-invert ``eigsh``), not by :func:`pipeline.modal.eigen.mean_modes`: the dynamics library
    is also used on plain :class:`LinearSystem` test systems, which have no DoF table, and
    ``mean_modes`` needs one (its rigid-mode count and report,
    :func:`pipeline.modal.eigen.rigid_basis`).

    Raises
    ------
    ValueError if the rigid-mode count is inconsistent with the eigenvalues, or a kept mode is
    not mass-normalisable.
    """
    k = sp.csr_matrix(system.stiffness)
    m = sp.csr_matrix(system.mass)
    n = k.shape[0]
    nb = null_space(k)  # the rigid kinematic mode(s), Euclid-orthonormal, count unchecked
    r = nb.shape[1]
    if eigen is not None:
        lam = (2.0 * np.pi * np.asarray(eigen.frequencies, float)) ** 2
        phi = np.asarray(eigen.shapes, float)
        if phi.shape != (n, lam.size):
            raise ValueError(f"eigen shapes {phi.shape} do not fit {n} DoFs and {lam.size} modes")
    elif n <= dense_limit:
        lam, phi = sla.eigh(k.toarray(), m.toarray())
        lam, phi = lam[r:], phi[:, r:]
    else:
        diag = k.diagonal() / np.maximum(m.diagonal(), 1e-300)
        sigma = -1e-6 * float(np.median(diag[diag > 0]))
        count = min(n - r - 1, n_modes or 200)
        while True:  # with a frequency limit: more modes until one lies above it
            lam, phi = spla.eigsh(sp.csc_matrix(k), k=count + r, M=sp.csc_matrix(m),
                                  sigma=sigma, which="LM")
            order = np.argsort(lam)
            lam, phi = lam[order][r:], phi[:, order][:, r:]
            top = np.sqrt(max(lam[-1], 0.0)) / (2.0 * np.pi)
            if (n_modes is not None or max_frequency is None or top > max_frequency
                    or count >= n - r - 1):
                break
            count = min(n - r - 1, 2 * count)
    if lam.size and lam[0] <= 0:
        raise ValueError(f"non-positive elastic eigenvalue {lam[0]:.3e} after removing {r} "
                         "rigid mode(s): check the supports")
    freq = np.sqrt(lam) / (2.0 * np.pi)
    keep = np.ones(freq.size, bool)
    if max_frequency is not None:
        keep &= freq <= max_frequency
    idx = np.flatnonzero(keep)
    if n_modes is not None:
        idx = idx[:n_modes]
    phi, freq, lam = phi[:, idx], freq[idx], lam[idx]
    # mass-normalise explicitly (eigh already does; eigsh may not)
    mm = np.einsum("ij,ij->j", phi, m @ phi)
    phi = phi / np.sqrt(mm)
    omega = np.sqrt(lam)
    d = sp.csr_matrix(system.mesh_vectors)
    b = np.asarray((d @ phi).T)
    kbar = np.asarray(system.mesh_stiffness, float)
    rho = kbar[None, :] * b**2 / lam[:, None] if lam.size else np.zeros((0, d.shape[0]))
    cmat = None
    if damping_ratio is None:
        cm = phi.T @ (sp.csr_matrix(system.damping) @ phi)
        dg = np.diag(cm).copy()
        off = cm - np.diag(dg)
        if np.abs(off).max(initial=0.0) > 1e-8 * max(np.abs(dg).max(initial=0.0), 1e-300):
            cmat = 0.5 * (cm + cm.T)
        zeta = dg / (2.0 * omega)
    else:
        zeta = np.broadcast_to(np.asarray(damping_ratio, float), freq.shape).copy()
    gyro = {name: phi.T @ (sp.csr_matrix(g) @ phi) for name, g in system.gyroscopic.items()}
    if residual and d.shape[0]:
        full = static_pinv(system, d.toarray().T, nb)
        res = full - phi @ (b / lam[:, None])
    else:
        res = np.zeros((n, d.shape[0]))
    return ModalReduction(phi, freq, zeta, cmat, gyro, b, res, nb, rho)
