"""Static solution K q = F with the rigid kinematic mode(s) removed by projection.

A drive train free in torsion has the kinematic rotation (all shafts spinning together at
the gear ratios) in the null space of K (docs/frames.md §5). It is removed by projection, never
by a ground spring:

1. :func:`null_space` finds an orthonormal basis N of ker K from the diagonally scaled matrix
   K_s = S K S, S = diag(K)^(-1/2) (dense ``eigh`` for small models, shifted subspace
   iteration on a sparse LU otherwise); eigenvalues below ``tol`` × λ_max(K_s) count as zero.
2. :func:`rigid_modes` checks their number against what the supports allow (``expected``,
   normally 1) and otherwise raises :class:`SingularSupportError` naming the DoFs that take
   part in the zero-energy motions (diagonal of the projector N Nᵀ, basis-independent).
3. :func:`solve_static` requires F to be self-equilibrated (|Nᵀ F| ≤ rtol |F|: the input
   torque balanced by the output reaction), projects it, F_p = F − N Nᵀ F, and solves the
   bordered system [[K, c M N], [c (M N)ᵀ, 0]] [q; λ] = [F_p; 0] (M = I without a mass
   matrix), which gives the solution of K q = F_p that is M-orthogonal to the null space,
   q = K̄⁺ F_p with (M N)ᵀ q = 0 (docs/solvers.md §2.4).

The one rigid-mode convention (docs/solvers.md §2.4): a static solution is M-orthogonal to
the rigid modes whenever the mass matrix is known, (M N)ᵀ q = 0 (zero momentum of the
kinematic spin). That is what the modal expansion needs: the elastic modes are M-orthogonal
to N, so the static residual K̄⁺Dᵀ − Σ φ_j b_jᵀ/ω_j² lies in their span only with this
convention; the dynamic solvers' K̄⁺ (:func:`pipeline.dynamics.model.static_pinv`) is this
function with the mass matrix, and so is the model stage's static displacement
(``pipeline.stages.model.solve_static``). Without a mass matrix (stiffness-only checks) the
metric is the identity, Nᵀ q = 0. Two solutions of K̄ q = F differ by a multiple of the
kinematic mode only, which strains nothing: mesh forces and bearing loads are the same.

Loads: mesh force k̄ D q along the STE direction (:func:`mesh_forces`; a mesh distributed over
the face width sums its slices, Σ_s k̄ w_s (D_s q − e_s), and the slice separations e_s enter
the static load as Σ_s k̄ w_s e_s D_sᵀ, :func:`gap_load`, self-equilibrated because every D_s
annihilates the kinematic mode); bearing loads
F_B = K_B q_B (+ C_B q̇_B), the load the shaft exerts on the housing, 6 components
(Fx, Fy, Fz, Mx, My, Mz) in the housing frame at the bearing node (docs/equations.md §6, eq. 11).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike

from .assembly import DofTable, dofs_of
from .bearing import link_transform
from .frames import local_frame
from .model import DriveTrain


class SingularSupportError(ValueError):
    """The stiffness matrix has more (or fewer) zero-energy modes than the supports allow."""


def _scaling(k: sp.spmatrix) -> np.ndarray:
    d = np.asarray(k.diagonal(), dtype=float)
    s = np.ones_like(d)
    pos = d > 0
    s[pos] = 1.0 / np.sqrt(d[pos])
    return s


def _sparse_null(ks, tol: float, max_modes: int) -> np.ndarray:
    """Null vectors of a scaled symmetric PSD matrix by shifted subspace (inverse) iteration.

    (K_s + μI)⁻¹ with μ = 1e-9 × the Gershgorin bound of λ_max amplifies the zero modes by
    ≥ (λ₁ + μ)/μ per step against any mode λ₁ ≥ tol λ_max, so a few steps separate them; the
    Rayleigh–Ritz values never fall below the true eigenvalues (interlacing), so a non-zero
    mode is never counted as zero. The block grows until it holds a non-zero Ritz value.
    """
    n = ks.shape[0]
    lam_max = float(abs(ks).sum(axis=1).max())  # Gershgorin bound of λ_max(K_s)
    mu = 1e-9 * lam_max
    lu = spla.splu(sp.csc_matrix(ks + mu * sp.eye(n, format="csc")))
    rng = np.random.default_rng(20240611)  # deterministic start block
    p = min(8, n)
    while True:
        x = rng.standard_normal((n, p))
        count_prev = -1
        for it in range(60):
            x, _ = np.linalg.qr(lu.solve(x))
            h = x.T @ (ks @ x)
            w, u = np.linalg.eigh(0.5 * (h + h.T))
            x = x @ u
            zero = w < tol * lam_max
            count = int(zero.sum())
            res = np.linalg.norm(ks @ x[:, zero] - x[:, zero] * w[zero], axis=0)
            if it >= 2 and count == count_prev and (count == 0 or res.max() < 1e-9):
                break
            count_prev = count
        if count < p or p >= min(max_modes, n):
            return x[:, zero]
        p = min(2 * p, n)


def null_space(k: ArrayLike | sp.spmatrix, tol: float = 1e-12, dense_limit: int = 600,
               max_modes: int = 64) -> np.ndarray:
    """Orthonormal basis (n × r) of the null space of a symmetric stiffness matrix.

    Parameters
    ----------
    k : symmetric (sparse or dense) stiffness matrix, n × n
    tol : eigenvalues of the scaled matrix below tol × λ_max count as zero [1]
    dense_limit : use dense ``eigh`` up to this size, sparse subspace iteration above
    max_modes : give up searching beyond this many zero modes
    """
    k = sp.csr_matrix(k)
    n = k.shape[0]
    s = _scaling(k)
    ks_full = sp.csr_matrix(sp.diags(s) @ k @ sp.diags(s))
    ks = 0.5 * (ks_full + ks_full.T)
    asym = spla.norm(ks_full - ks_full.T) > 1e-12 * max(spla.norm(ks_full), 1e-300)
    if n <= dense_limit:
        lam, vec = sla.eigh(ks.toarray())
        lam_max = max(abs(lam[-1]), abs(lam[0]), 1e-300)
        zero = np.abs(lam) < tol * lam_max
        y = vec[:, zero]
    else:
        y = _sparse_null(ks, tol, max_modes)
    if asym and y.shape[1]:
        # a non-symmetric K (cross-coupled bearings): its left and right null spaces must be
        # those of the symmetric part for the projection to hold
        res = max(np.abs(ks_full @ y).max(), np.abs(ks_full.T @ y).max())
        if res > 1e-6:
            raise ValueError(
                "the null space of the non-symmetric stiffness matrix differs from that of its "
                "symmetric part; leave cross-coupled bearing terms out of the static stiffness"
            )
    x = s[:, None] * y
    if x.shape[1] == 0:
        return x
    q, _ = np.linalg.qr(x)
    return q


def describe_null_space(basis: np.ndarray, dofs: DofTable | None = None,
                        threshold: float = 1e-3) -> str:
    """Human-readable list of the DoFs taking part in the zero-energy motions.

    Participation p_i = (N Nᵀ)_ii (independent of the basis); DoFs with p_i > threshold ×
    max p are listed, grouped by shaft and DoF name with their stations.
    """
    p = np.einsum("ij,ij->i", basis, basis)
    if p.size == 0 or p.max() == 0:
        return "no zero-energy motion"
    sel = np.flatnonzero(p > threshold * p.max())
    if dofs is None:
        return "DoFs " + ", ".join(str(i) for i in sel)
    groups: dict[tuple[str, str], list[float]] = {}
    for i in sel:
        groups.setdefault((str(dofs.shaft[i]), str(dofs.dof[i])), []).append(dofs.station[i])
    parts = []
    for (shaft, name), st in groups.items():
        parts.append(f"shaft {shaft!r} {name} at {len(st)} node(s), stations "
                     f"{min(st):.6g}..{max(st):.6g} m")
    return "; ".join(parts)


def describe_null_space_by_shaft(basis: np.ndarray, model: DriveTrain,
                                 threshold: float = 1e-3) -> str:
    """Zero-energy motions in shaft terms: per shaft, which of axial translation, radial
    translation, spin rotation and tilt take part (participation in each shaft's local frame,
    threshold × the largest)."""
    kinds = ("axial translation", "radial translation", "spin rotation", "tilt")
    parts = {}
    for s in model.shafts:
        r = local_frame(s.axis)
        idx = [i for i, n in enumerate(model.nodes) if n.shaft == s.name]
        if not idx:
            continue
        blocks = basis.reshape(len(model.nodes), 6, -1)[idx]  # (n, 6, r)
        tr = np.einsum("ij,njr->nir", r, blocks[:, :3])
        ro = np.einsum("ij,njr->nir", r, blocks[:, 3:])
        parts[s.name] = [np.sum(tr[:, 0] ** 2), np.sum(tr[:, 1:] ** 2), np.sum(ro[:, 0] ** 2),
                         np.sum(ro[:, 1:] ** 2)]
    top = max((max(v) for v in parts.values()), default=0.0)
    out = []
    for name, v in parts.items():
        sel = [kinds[j] for j in range(4) if v[j] > threshold * top]
        if sel:
            out.append(f"shaft {name!r}: " + ", ".join(sel))
    return "; ".join(out) if out else "no zero-energy motion"


def zero_energy_motions(basis: np.ndarray, dofs: DofTable | None = None,
                        model: DriveTrain | None = None) -> str:
    """The zero-energy motions of a null-space basis in words: in shaft terms when ``model``
    is given (:func:`describe_null_space_by_shaft`), followed by the DoFs involved
    (:func:`describe_null_space`)."""
    what = describe_null_space(basis, dofs)
    if model is not None:
        what = describe_null_space_by_shaft(basis, model) + " (" + what + ")"
    return what


def expected_rigid_modes(model: DriveTrain) -> int:
    """Number of kinematic (rigid spin) modes the supports allow.

    Shafts joined by meshes or by between-node bearings/couplings with a torsional stiffness
    form torsional trains (union-find); each train without a torsional ground restraint (a
    ground bearing with stiffness about its shaft's spin axis, aᵀ K_θθ a > 0) contributes one
    mode: the whole train spinning at its gear ratios. Any further zero mode is a support
    defect.
    """
    names = [s.name for s in model.shafts]
    parent = {n: n for n in names}

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    def join(a, b):
        parent[find(a)] = find(b)

    for m in model.meshes:
        join(model.nodes[m.nodes[0]].shaft, model.nodes[m.nodes[1]].shaft)
    grounded = set()
    for b in model.bearings:
        if b.other is not None:
            a = model.axis_of(b.node)
            if a @ np.asarray(b.stiffness)[3:, 3:] @ a > 0:  # transmits torque about the axis
                join(model.nodes[b.node].shaft, model.nodes[b.other].shaft)
    for b in model.bearings:
        if b.other is None:
            a = model.axis_of(b.node)
            if a @ np.asarray(b.stiffness)[3:, 3:] @ a > 0:
                grounded.add(find(model.nodes[b.node].shaft))
    roots = {find(n) for n in names}
    return len(roots - grounded)


def rigid_modes(k: ArrayLike | sp.spmatrix, expected: int | None = None,
                dofs: DofTable | None = None, tol: float = 1e-12, dense_limit: int = 600,
                model: DriveTrain | None = None, allow_extra: bool = False) -> np.ndarray:
    """Null space of K, checked against the number of zero modes the supports allow.

    Parameters
    ----------
    k : stiffness matrix (mean mesh stiffnesses included)
    expected : number of rigid modes allowed (1: the kinematic rotation of the whole train;
        0 for a train grounded in torsion); None: :func:`expected_rigid_modes` of ``model``
        (1 without a model)
    dofs : DoF table, for the error message (housing-frame DoF names and stations)
    tol, dense_limit : see :func:`null_space`
    model : the drive train, for an error message in shaft terms (axial, radial, spin, tilt)
    allow_extra : keep more zero modes than allowed, with a RuntimeWarning, instead of raising

    Returns
    -------
    N (n × r), orthonormal (Nᵀ N = I) [1]

    Raises
    ------
    SingularSupportError when the count differs (fewer, always; more, unless ``allow_extra``),
    naming the DoFs involved.
    """
    if expected is None:
        expected = 1 if model is None else expected_rigid_modes(model)
    basis = null_space(k, tol=tol, dense_limit=dense_limit)
    r = basis.shape[1]
    if r != expected:
        msg = (f"stiffness matrix has {r} zero-energy mode(s) but the supports allow "
               f"{expected}: the model is {'under' if r > expected else 'over'}-constrained; "
               f"zero-energy motions involve: {zero_energy_motions(basis, dofs, model)}")
        if r < expected or not allow_extra:
            raise SingularSupportError(msg)
        warnings.warn(msg, RuntimeWarning, stacklevel=2)
    return basis


def solve_static(k: ArrayLike | sp.spmatrix, f: ArrayLike, basis: np.ndarray | None = None,
                 expected: int | None = None, dofs: DofTable | None = None, rtol: float = 1e-8,
                 model: DriveTrain | None = None,
                 mass: ArrayLike | sp.spmatrix | None = None) -> np.ndarray:
    """Static displacement q = K̄⁺ F [m, rad] of K q = F, M-orthogonal to the rigid mode(s),
    (M N)ᵀ q = 0 (Nᵀ q = 0 without ``mass``; the convention of the module docstring,
    docs/solvers.md §2.4).

    Parameters
    ----------
    k : stiffness matrix (n × n) [N/m …]
    f : load vector (n,) or (n, m) [N, N·m]; must be self-equilibrated
    basis : null-space basis N, Euclid-orthonormal (from :func:`rigid_modes` or
        :func:`null_space`); computed by :func:`rigid_modes` when None
    expected, dofs, model : passed to :func:`rigid_modes`
    rtol : allowed work of F on the rigid modes, |Nᵀ F| ≤ rtol |F| [1]
    mass : mass matrix M (n × n) [kg …] of the orthogonality (M N)ᵀ q = 0; None: the
        identity, Nᵀ q = 0

    Raises
    ------
    ValueError if F is not self-equilibrated (it would drive the free kinematic motion).
    """
    k = sp.csc_matrix(k)
    f = np.asarray(f, dtype=float)
    vec = f.ndim == 1
    f2 = f[:, None] if vec else f
    if basis is None:
        basis = rigid_modes(k, expected=expected, dofs=dofs, model=model)
    r = basis.shape[1]
    work = basis.T @ f2
    norm = np.linalg.norm(f2, axis=0)
    if np.any(np.linalg.norm(work, axis=0) > rtol * np.maximum(norm, 1e-300)):
        raise ValueError(
            "load is not self-equilibrated: it does work on the rigid kinematic mode "
            f"(|N^T F| = {np.linalg.norm(work, axis=0).tolist()} vs |F| = {norm.tolist()}); "
            "balance the input torque with the output reaction"
        )
    fp = f2 - basis @ work
    n = k.shape[0]
    if r == 0:
        q = spla.splu(k).solve(fp)
    else:
        rhs = np.vstack([fp, np.zeros((r, fp.shape[1]))])
        sol = spla.splu(bordered_matrix(k, basis, mass)).solve(rhs)
        q = sol[:n]
    return q[:, 0] if vec else q


def bordered_matrix(k: ArrayLike | sp.spmatrix, basis: np.ndarray,
                    mass: ArrayLike | sp.spmatrix | None = None) -> sp.csc_matrix:
    """[[K, c B], [c Bᵀ, 0]] of :func:`solve_static`, B = M N (N without ``mass``), scaled by
    c = mean |diag K| so that both blocks weigh alike (K itself without rigid modes)."""
    k = sp.csc_matrix(k)
    if basis.shape[1] == 0:
        return k
    c = float(np.abs(k.diagonal()).mean()) or 1.0
    nb = sp.csc_matrix(c * (basis if mass is None else sp.csr_matrix(mass) @ basis))
    return sp.bmat([[k, nb], [nb.T, None]], format="csc")


def static_condition(k: ArrayLike | sp.spmatrix, basis: np.ndarray,
                     mass: ArrayLike | sp.spmatrix | None = None) -> float:
    """1-norm condition number κ₁ = ‖A‖₁ ‖A⁻¹‖₁ [1] of the static system A of
    :func:`solve_static` (:func:`bordered_matrix`), ‖A⁻¹‖₁ by Higham's block estimator
    (``scipy.sparse.linalg.onenormest``, Higham & Tisseur 2000; exact for small n, else a
    lower bound, usually within a factor 3). A near-zero bearing stiffness or a nearly free
    mechanism shows as a large κ₁: the static solution loses about log₁₀ κ₁ digits
    (:data:`pipeline.numerics.STATIC_CONDITION_LIMIT`). inf when A is singular."""
    a = bordered_matrix(k, basis, mass)
    try:
        lu = spla.splu(a)
    except RuntimeError:  # exactly singular
        return float("inf")
    inverse = spla.LinearOperator(a.shape, matvec=lu.solve, dtype=float,
                                  rmatvec=lambda x: lu.solve(x, trans="T"))
    return float(spla.norm(a, 1) * spla.onenormest(inverse))


def shaft_speed_ratios(model: DriveTrain, basis: np.ndarray,
                       input_node: int) -> dict[str, float]:
    """Spin of each shaft about its axis per unit spin of ``input_node``'s shaft [1].

    Read from the kinematic mode (a one-column ``basis`` of :func:`rigid_modes`): the mean
    rotation of each shaft's nodes about its axis divided by that of the input node. Use it
    for the gyroscopic terms, Ω_s = ratio_s Ω_input.
    """
    if basis.shape[1] != 1:
        raise ValueError(f"need exactly one kinematic mode, got {basis.shape[1]}")
    phi = basis[:, 0].reshape(-1, 6)
    ref = phi[input_node, 3:] @ model.axis_of(input_node)
    if abs(ref) < 1e-12 * np.abs(phi).max():
        raise ValueError("the input node does not take part in the kinematic mode")
    out = {}
    for s in model.shafts:
        idx = [i for i, n in enumerate(model.nodes) if n.shaft == s.name]
        a = np.asarray(s.axis)
        out[s.name] = float(np.mean(phi[idx, 3:] @ a) / ref) if idx else 0.0
    return out


def mesh_frequency_per_rpm(model: DriveTrain, ratios: Mapping[str, float],
                           teeth: ArrayLike) -> np.ndarray:
    """Mesh frequency per input speed fe_m / N = z₁,m |r_m| / 60 [Hz/rpm] of every mesh.

    The driving gear (pinion) of mesh m sits at ``mesh.nodes[0]``; its shaft turns at
    |r_m| N rpm for an input speed N [rpm], r_m that shaft's speed ratio, and engages z₁,m
    teeth per revolution, so fe_m = z₁,m |r_m| N / 60 [Hz]. The one source of the mesh
    frequency: the stages, the Campbell diagram and the critical speeds scale it by N.

    Parameters
    ----------
    model : drive train (mesh order, and the pinion's shaft of each mesh)
    ratios : spin of each shaft per unit input spin [1], by shaft name
        (:func:`shaft_speed_ratios`, or the model file's ``shaft_speed_ratio``)
    teeth : z₁,m, tooth count of each mesh's driving gear, in mesh order (the model file's
        ``pinion_teeth``)

    Returns
    -------
    fe_m / N (n_mesh,) [Hz/rpm]
    """
    z = np.asarray(teeth, dtype=float).reshape(-1)
    if z.size != len(model.meshes):
        raise ValueError(f"{z.size} tooth counts for {len(model.meshes)} meshes")
    if np.any(z <= 0):
        raise ValueError("tooth counts must be positive")
    r = np.array([abs(ratios[model.nodes[m.nodes[0]].shaft]) for m in model.meshes],
                 dtype=float)
    return z * r / 60.0


def balanced_torque_load(model: DriveTrain, basis: np.ndarray, input_node: int,
                         input_torque: float, output_node: int) -> tuple[np.ndarray, float]:
    """Self-equilibrated torque load: input torque [N·m] about the input shaft axis at
    ``input_node`` and the output reaction about the output shaft axis at ``output_node``.

    The reaction T_out = −T_in φ_in / φ_out (φ the kinematic-mode spins) makes the load do no
    work on the kinematic mode. Returns (F (n_dof,), T_out [N·m]).
    """
    phi = basis[:, 0].reshape(-1, 6)
    p_in = phi[input_node, 3:] @ model.axis_of(input_node)
    p_out = phi[output_node, 3:] @ model.axis_of(output_node)
    if abs(p_out) < 1e-12 * np.abs(phi).max():
        raise ValueError("the output node does not take part in the kinematic mode")
    t_out = -input_torque * p_in / p_out
    f = torque_load(model, input_node, input_torque) + torque_load(model, output_node, t_out)
    return f, float(t_out)


def _pair(m, q):
    return q[np.concatenate([dofs_of(m.nodes[0]), dofs_of(m.nodes[1])])]


def mesh_forces(model: DriveTrain, q: ArrayLike) -> np.ndarray:
    """Mesh forces k̄_m D_m q [N] along each mesh's STE direction (positive = compression);
    for a distributed mesh the sum of its slice loads Σ_s k̄ w_s (D_s q − e_s).

    The force vector on the driven gear is this value times the mesh's w (:class:`MeshGeometry`
    ``direction``); on the driver it is the opposite.
    """
    q = np.asarray(q)
    out = [m.stiffness * (np.asarray(m.vector) @ _pair(m, q)) if m.slices is None
           else float(np.sum(slice_loads(model, q, m)))
           for m in model.meshes]
    return np.array(out, dtype=np.result_type(q, float))


def slice_loads(model: DriveTrain, q: ArrayLike, mesh) -> np.ndarray:
    """Row loads W_r = k̄_r (D_r q − e_r) [N] of one mesh (a :class:`Mesh` of ``model``):
    one value for a single point, one per slice for a distributed mesh (real static q)."""
    vec, k, _, gap = mesh.rows()
    return k * (vec @ _pair(mesh, np.asarray(q, float)) - gap)


def gap_load(model: DriveTrain) -> np.ndarray:
    """Load vector Σ_r k̄_r e_r D_rᵀ (n_dof,) [N, N·m] of the slice separations (zero without
    distributed meshes); add it to the applied load of the static problem."""
    f = np.zeros(model.n_dof)
    for m in model.meshes:
        vec, k, _, gap = m.rows()
        if np.any(gap):
            f[np.concatenate([dofs_of(m.nodes[0]), dofs_of(m.nodes[1])])] += (k * gap) @ vec
    return f


def bearing_load_operators(model: DriveTrain) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Sparse operators (6 n_bearing × n_dof) with F_B = B_K q + B_C q̇ (rows: bearing-major,
    components Fx, Fy, Fz, Mx, My, Mz; see :func:`bearing_loads` for the sign convention)."""
    rows, cols, vk, vc = [], [], [], []
    for i, b in enumerate(model.bearings):
        if b.other is None:
            t = np.eye(6)
            idx = dofs_of(b.node)
        else:
            t = link_transform(model.nodes[b.node].position, model.nodes[b.other].position,
                               b.point)
            idx = np.concatenate([dofs_of(b.node), dofs_of(b.other)])
        bk = np.asarray(b.stiffness, dtype=float) @ t
        bc = np.asarray(b.damping, dtype=float) @ t
        rows.append(np.repeat(6 * i + np.arange(6), idx.size))
        cols.append(np.tile(idx, 6))
        vk.append(bk.ravel())
        vc.append(bc.ravel())
    shape = (6 * len(model.bearings), model.n_dof)
    if not rows:
        return sp.csr_matrix(shape), sp.csr_matrix(shape)
    r, c = np.concatenate(rows), np.concatenate(cols)
    return (sp.csr_matrix((np.concatenate(vk), (r, c)), shape=shape),
            sp.csr_matrix((np.concatenate(vc), (r, c)), shape=shape))


def bearing_loads(model: DriveTrain, q: ArrayLike, qdot: ArrayLike | None = None) -> np.ndarray:
    """Bearing loads F_B = K_B q_B (+ C_B q̇_B) [N, N·m], array (n_bearing, 6, ...).

    Components Fx, Fy, Fz, Mx, My, Mz in the housing frame: the load the shaft exerts on the
    housing (ground bearings, at the bearing node), or for a bearing/coupling between two
    nodes the load that ``node``'s side exerts on ``other``'s side at the bearing point.
    ``q`` (n_dof, ...) [m, rad] may carry trailing dimensions (lines, speeds) and be complex;
    ``qdot`` [m/s, rad/s] (same shape; i ω q for a harmonic) adds the damping part.
    """
    q = np.asarray(q)
    bk, bc = bearing_load_operators(model)
    flat = q.reshape(q.shape[0], -1)
    out = bk @ flat
    if qdot is not None:
        out = out + bc @ np.asarray(qdot).reshape(q.shape[0], -1)
    return np.asarray(out).reshape((len(model.bearings), 6) + q.shape[1:])


def nodal_load(model: DriveTrain, node: int, force: ArrayLike = (0.0, 0.0, 0.0),
               moment: ArrayLike = (0.0, 0.0, 0.0)) -> np.ndarray:
    """Global load vector (n_dof,) with a force [N] and moment [N·m] at ``node`` (housing)."""
    f = np.zeros(model.n_dof)
    f[dofs_of(node)] = np.concatenate([np.asarray(force, float), np.asarray(moment, float)])
    return f


def torque_load(model: DriveTrain, node: int, torque: float) -> np.ndarray:
    """Global load vector of a torque [N·m] about the spin axis of ``node``'s shaft."""
    return nodal_load(model, node, moment=torque * model.axis_of(node))
