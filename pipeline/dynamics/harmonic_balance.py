"""Harmonic balance reduced to the mesh deflections (default solver, docs/solvers.md §2).

With two-sided lattice coefficients q(t) = Σ_k X_k e^{i ω_k t},
ω_k = 2π (Σ_m k_m fe_m + Σ_s j_s f_s) (mesh orders k_m, shaft orders j_s of the shafts whose
rotation orders appear in an excitation, :mod:`pipeline.dynamics.lattice`), the balance of
the equation of docs/equations.md §1 reads

    Z(ω_k) X_k + Σ_m D_mᵀ Σ_o g_{m,o} y_m(k − o) = Σ_m e_m(k) D_mᵀ ,  y_m(k) = D_m X_k,

Z(ω) = K̄ − ω²M + iωC(Ω), g_{m,o} the two-sided lines of δk_m at the lattice offsets
o = n e_m + j e_s(m) (line i of a signal over P mesh periods at i = nP + j,
:mod:`pipeline.dynamics.placement`; j = 0 without shaft orders), e_m the lines of k_m δ_s,m
placed the same way. Each parametric term is rank one, so with the mesh receptances
H(ω) = D Z(ω)⁻¹ Dᵀ (n_mesh × n_mesh) the balance collapses to (I + H T) y = H f on the lattice
(T the Toeplitz coupling of the δk lines, f the excitation lines), and the outputs follow from
Y_k = (A + iω_k B) Z(ω_k)⁻¹ Dᵀ (f_k − (T y)_k).

Rows and lattice dimensions: the sums above run over mesh *rows* r (one per single-point mesh,
one per slice of a mesh distributed over the face width), each with its own D_r, δk_r, δ_s,r,
and the lattice has one dimension per mesh frequency. Row r lives on dimension d(r)
(``MeshExcitation.dimension``, default the identity): its coupling lines g_{r,o} shift along
the offsets o = n e_{d(r)} + j e_{s(d(r))} of its mesh dimension (and that mesh's shaft
dimension, if any), its forcing sits at those offsets, and the unknowns are y_{k,r} = D_r X_k
for every
row, so a mesh of S slices contributes the rank-S parametric term Σ_s δk_s(t) D_sᵀ D_s.
The unknown (k, r) sits at index k·R + r (R rows).

Receptances come either from the modal basis of the mean system (``method="modal"``: diagonal
modal damping or the projected damping + gyroscopic matrices, plus the static residual
K̄⁺Dᵀ − Σ_kept φ_j b_jᵀ/ω_j²) or from sparse direct solves of Z(ω) (``method="direct"``, for
strong gyroscopic coupling). At ω = 0 (the mean, and commensurate lattice points summing to
0 Hz) Z is singular because of the rigid kinematic mode; K̄⁺ (M-orthogonal to it) is used.

Convergence controls (defaults): ``harmonics`` N = 6 per mesh (docs/solvers.md §2.3: N = 6 matches
14 to 6–7 digits with 3 stiffness/STE lines); the box lattice |k_m| ≤ N; the modal basis as built
by :func:`pipeline.dynamics.model.modal_basis` (all modes, residual correction on). Lines of the
excitation above N are truncated. Check with
:func:`pipeline.dynamics.convergence.check_convergence`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .lattice import (
    Lattice,
    LineGroups,
    as_speed_mesh,
    build_lattice,
    group_lines,
    mesh_frequency_ratios,
    reachable,
)
from .model import (
    MeshExcitation,
    ModalBasis,
    OutputOperator,
    mesh_damping_force,
    modal_basis,
    row_dimensions,
    static_pinv,
)
from .placement import ShaftLayout, place_lines, shaft_layout, two_sided_shaft
from .stability import mark_unstable

__all__ = [
    "DEFAULT_HARMONICS", "ReducedProblem", "Response", "SolverTrouble", "apply_coupling",
    "assemble_response", "finish_response", "lattice_omegas", "modal_damping", "output_stack",
    "point_receptances", "prepare", "receptance_chunks", "receptances", "reduced_problem",
    "solve_harmonic_balance", "solve_reduced", "static_offset", "two_sided",
]

DEFAULT_HARMONICS = 6


class SolverTrouble(RuntimeError):
    """Numerical trouble (singular reduced system, non-convergence) at given speed points."""


@dataclass(frozen=True, eq=False)
class Response:
    """Steady-state periodic response as line spectra (docs/conventions.md §2).

    x(t) = Re Σ_l X_l e^{i 2π f_l t}, one-sided complex peak amplitudes, 0 Hz line = mean,
    t = 0 at pinion angle 0.

    frequencies : f_l (n_speed, n_line) [Hz]
    mesh_orders : representative mesh orders (n_line, n_mesh) [1], one column per mesh
        dimension (f_l = Σ_m mesh_orders_m fe_m + Σ_s shaft_orders_s f_s)
    line_members : per line, every lattice point summed into it (k_i, n_mesh + n_shaft) [1]
        (mesh orders, then shaft orders)
    mesh_frequencies : fe_m (n_speed, n_mesh) [Hz], one per mesh dimension
    dte : dynamic transmission error D_r q of every mesh row (n_speed, n_row, n_line) [m]
        (one row per mesh, or per slice of a distributed mesh)
    mesh_force : total dynamic mesh force of every row along the STE direction
        F_r(t) = W_r + k_r(t)(D_r q − δ_s,r(t)) + c_r D_r q̇ (n_speed, n_row, n_line) [N]
        (elastic and viscous parts of the tooth force); its mean is W_r in the quasi-static
        limit (positive = compression); sum the rows of a mesh for its force
    outputs : name → (n_speed, n_row, n_line) complex line amplitudes of each output operator
    stable : (n_speed,) bool, False where the system is parametrically unstable (amplitudes
        there are NaN unless the caller asked to keep them); all True when not checked
    stability_reason : per speed, why it was flagged ("" when stable)
    method : solver used; harmonics : N
    diagnostics : solver-specific figures (iterations, fallbacks, steps, ...)
    shaft_orders : representative shaft orders j_s of each line (n_line, n_shaft) [1]
    shafts : names of the shaft dimensions (n_shaft,); shaft_harmonics : J
    stability_margin : (n_speed,) largest Floquet growth rate max Re(s)/(2π fe_1) [1] of the
        free vibrations (> 0: unstable; see :mod:`pipeline.dynamics.monodromy`); NaN where not
        computed, None when no stability check ran
    """

    frequencies: np.ndarray
    mesh_orders: np.ndarray
    line_members: tuple[np.ndarray, ...]
    mesh_frequencies: np.ndarray
    dte: np.ndarray
    mesh_force: np.ndarray
    outputs: dict[str, np.ndarray]
    stable: np.ndarray
    stability_reason: tuple[str, ...]
    method: str
    harmonics: int
    diagnostics: dict = field(default_factory=dict)
    shaft_orders: np.ndarray | None = None
    shafts: tuple[str, ...] = ()
    shaft_harmonics: int = 0

    stability_margin: np.ndarray | None = None

    def __post_init__(self):
        if self.shaft_orders is None:
            object.__setattr__(self, "shaft_orders",
                               np.zeros((self.mesh_orders.shape[0], 0), int))

    @property
    def n_line(self) -> int:
        return self.mesh_orders.shape[0]

    def line(self, orders, shaft_orders=None) -> int:
        """Index of the line holding the lattice point of mesh orders ``orders`` (an int for one
        mesh; or all D orders) and shaft orders ``shaft_orders`` (default 0)."""
        k = np.atleast_1d(np.asarray(orders, int))
        d = self.mesh_orders.shape[1] + self.shaft_orders.shape[1]
        if k.size < d:
            j = np.zeros(d - k.size, int) if shaft_orders is None else np.atleast_1d(
                np.asarray(shaft_orders, int))
            k = np.concatenate([k, j])
        for i, mem in enumerate(self.line_members):
            if np.any(np.all(mem == k, axis=1)):
                return i
        raise KeyError(f"orders {k.tolist()} are not among the reported lines")


# ---------------------------------------------------------------------------- excitation


def two_sided(lines: np.ndarray, n_max: int) -> np.ndarray:
    """Two-sided coefficients c_n, n = −n_max…n_max, of x(t) = Re Σ_n X_n e^{inωt}
    (c_0 = X_0, c_n = X_n/2, c_−n = conj(X_n)/2), truncated to n_max."""
    x = np.zeros(2 * n_max + 1, complex)
    lines = np.asarray(lines, complex)
    n = min(lines.size - 1, n_max)
    x[n_max] = lines[0].real
    x[n_max + 1:n_max + 1 + n] = 0.5 * lines[1:n + 1]
    x[n_max - n:n_max][::-1] = 0.5 * np.conj(lines[1:n + 1])
    return x


@dataclass(frozen=True, eq=False)
class ReducedProblem:
    """Speed-independent part of the reduced balance on a lattice.

    lattice, groups : the lattice and its physical lines
    coupling : T (P·R × P·R), sparse, unknown (p, r) of row r at index p·R + r [N/m]
    forcing : f (P·R,) lines of k_r δ_s,r placed on the lattice [N]
    ste : s (P·R,) lines of δ_s,r placed on the lattice [m]
    mean_stiffness : k̄_r (R,) [N/m]; loads : W_r (R,) [N]
    layout : the shaft dimensions (:class:`~pipeline.dynamics.placement.ShaftLayout`)
    dimensions : mesh dimension d(r) of every row (R,); None: the identity (R = n_mesh)
    """

    lattice: Lattice
    groups: LineGroups
    coupling: sp.csr_matrix
    forcing: np.ndarray
    ste: np.ndarray
    mean_stiffness: np.ndarray
    loads: np.ndarray
    layout: ShaftLayout | None = None
    dimensions: np.ndarray | None = None

    @property
    def n_row(self) -> int:
        """R, the number of mesh rows (unknowns per lattice point)."""
        return int(self.mean_stiffness.size)

    @property
    def row_dimensions(self) -> np.ndarray:
        """d(r) (R,) int."""
        if self.dimensions is None:
            return np.arange(self.n_row)
        return np.asarray(self.dimensions, int)

    def base_frequencies(self, mesh_frequencies: np.ndarray) -> np.ndarray:
        """Frequency of every lattice dimension (n_s, D) [Hz] (fe_m, then f_s)."""
        fe = np.atleast_2d(np.asarray(mesh_frequencies, float))
        return fe if self.layout is None else self.layout.base_frequencies(fe)


def _mesh_terms(me: MeshExcitation, n: int, jmax: int):
    """Placed two-sided δk offsets (n, j, g) within |n| ≤ 2N, |j| ≤ 2J (origin excluded) and
    the forcing and STE lines (n, j, e), (n, j, s) within |n| ≤ N, |j| ≤ J of one mesh row."""
    p = me.mesh_periods
    ig, g = two_sided_shaft(me.stiffness_lines)
    isd, sd = two_sided_shaft(me.ste_lines)
    ns, js, sv = place_lines(isd, sd, p, n, jmax)            # STE truncated to the lattice
    kept = np.zeros_like(sd)
    kept[np.isin(isd, ns * p + js)] = sd[np.isin(isd, ns * p + js)]
    e = np.convolve(g, kept)                                 # k δ_s, shaft orders
    ie = np.arange(-(ig.size // 2) - (isd.size // 2), ig.size // 2 + isd.size // 2 + 1)
    forcing = place_lines(ie, e, p, n, jmax)
    gn, gj, gv = place_lines(ig, g, p, 2 * n, 2 * jmax)
    ok = ~((gn == 0) & (gj == 0)) & (gv != 0)
    return (gn[ok], gj[ok], gv[ok]), forcing, (ns, js, sv)


def reduced_problem(meshes: Sequence[MeshExcitation], ratios: np.ndarray,
                    harmonics: int, shaft_harmonics: int | None = None,
                    prune: bool = True,
                    dimensions: Sequence[int] | None = None) -> ReducedProblem:
    """Build T, f and s of the reduced balance (docs/solvers.md §2) for mesh frequency ratios
    ``ratios`` = fe_m/fe_0 [1] (one per mesh dimension), N = ``harmonics`` and
    J = ``shaft_harmonics`` (shaft orders kept; None: all the excitation carries within
    |n| ≤ N, 0: none).

    One row per entry of ``meshes``, on the mesh dimensions ``dimensions`` (default
    :func:`pipeline.dynamics.model.row_dimensions`: the identity unless the rows name theirs;
    the slices of a distributed mesh share one). The lattice has one dimension per mesh and
    one per shaft whose orders appear in some excitation
    (:func:`~pipeline.dynamics.placement.shaft_layout`); lines are placed by
    :mod:`pipeline.dynamics.placement`. With shaft dimensions and ``prune``, the lattice keeps
    only the points reachable from the excitation (:func:`~.lattice.reachable`); without
    shaft dimensions it is the full box |k_m| ≤ N of the plain mesh lattice.
    """
    nm = len(meshes)
    n = harmonics
    dims = row_dimensions(meshes) if dimensions is None else np.asarray(dimensions, int)
    if dims.shape != (nm,):
        raise ValueError(f"{dims.size} lattice dimension(s) for {nm} mesh row(s)")
    nd = int(dims.max()) + 1
    layout = shaft_layout(meshes, ratios, harmonics, shaft_harmonics, dims)
    jmax = layout.shaft_harmonics
    ns = layout.n_shaft
    terms = []
    for r, me in enumerate(meshes):
        terms.append(_mesh_terms(me, n, jmax if layout.mesh_shaft[dims[r]] >= 0 else 0))
    dim = nd + ns

    def offsets(r, nn, jj):
        d = int(dims[r])
        o = np.zeros((nn.size, dim), np.int64)
        o[:, d] = nn
        if layout.mesh_shaft[d] >= 0:
            o[:, nd + layout.mesh_shaft[d]] = jj
        return o

    keep = None
    if ns and prune:
        src = [np.zeros((1, dim), np.int64)]
        for r, (_, fo, so) in enumerate(terms):
            src += [offsets(r, fo[0], fo[1]), offsets(r, so[0], so[1])]
        keep = reachable(nd, n, ns, jmax, np.concatenate(src),
                         [offsets(r, *t[0][:2]) for r, t in enumerate(terms)])
    lat = build_lattice(nd, n, ns, jmax, layout.weights, layout.shafts, keep)
    if layout.weights is not None:
        groups = group_lines(lat)
    else:
        ext = np.concatenate([np.asarray(ratios, float),
                              [ratios[layout.mesh_shaft.index(s)]
                               / layout.mesh_periods[layout.mesh_shaft.index(s)]
                               for s in range(ns)]])
        groups = group_lines(lat, ext)
    p = lat.size
    tr, tc, tv = [], [], []
    f = np.zeros(p * nm, complex)
    s = np.zeros(p * nm, complex)
    rows = np.arange(p)
    for r, ((gn, gj, gv), fo, so) in enumerate(terms):
        for o, val in zip(offsets(r, gn, gj), gv, strict=True):
            src = lat.shift_by(o)
            ok = src >= 0
            tr.append(rows[ok] * nm + r)
            tc.append(src[ok] * nm + r)
            tv.append(np.full(int(ok.sum()), val))
        for vec, (nn, jj, val) in ((f, fo), (s, so)):
            idx = lat.lookup(offsets(r, nn, jj))
            ok = idx >= 0
            np.add.at(vec, idx[ok] * nm + r, val[ok])
    kbar = np.array([me.mean_stiffness for me in meshes])
    loads = np.array([me.load() for me in meshes])
    if tr:
        t = sp.csr_matrix((np.concatenate(tv), (np.concatenate(tr), np.concatenate(tc))),
                          shape=(p * nm, p * nm))
    else:
        t = sp.csr_matrix((p * nm, p * nm), dtype=complex)
    return ReducedProblem(lat, groups, t, f, s, kbar, loads, layout,
                          None if dimensions is None and np.array_equal(dims, np.arange(nm))
                          else dims)


def apply_coupling(prob: ReducedProblem, y: np.ndarray) -> np.ndarray:
    """T y for lattice coefficients y (n_s, P·M) → (n_s, P·M) [N]."""
    return np.asarray((prob.coupling @ np.asarray(y).T).T)


# ---------------------------------------------------------------------------- receptances


def output_stack(outputs: Sequence[OutputOperator],
                 n_dof: int) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """The output operators stacked row-wise: displacement part A (n_out, n_dof) and velocity
    part B (n_out, n_dof), so that the outputs are y = A q + B q̇ [output units]. An output
    without a velocity part contributes zero rows to B; no outputs give (0, n_dof) matrices."""
    a = sp.vstack([o.displacement for o in outputs] or [sp.csr_matrix((0, n_dof))]).tocsr()
    b = sp.vstack([o.velocity if o.velocity is not None else sp.csr_matrix(o.displacement.shape)
                   for o in outputs] or [sp.csr_matrix((0, n_dof))]).tocsr()
    return a, b


def modal_damping(basis: ModalBasis, speeds: Mapping[str, float] | None) -> np.ndarray | None:
    """Modal damping matrix C_m(Ω) = C₀ + Σ_s Ω_s Φᵀ G_s Φ (m × m) [1/s], with C₀ the basis'
    projected damping Φᵀ C Φ (``damping_matrix``) or diag(2ζ_j ω_j), at the shaft speeds
    ``speeds`` (shaft name → Ω_s [rad/s]; shafts without a gyroscopic block, or at rest, add
    nothing). None when C_m is the diagonal 2ζω (no ``damping_matrix``, no spinning shaft)."""
    gyro = {k: v for k, v in (speeds or {}).items() if k in basis.gyroscopic and v != 0}
    if basis.damping_matrix is None and not gyro:
        return None
    c = (np.diag(2.0 * basis.damping_ratios * basis.omega) if basis.damping_matrix is None
         else basis.damping_matrix.copy())
    for name, om in gyro.items():
        c = c + float(om) * basis.gyroscopic[name]
    return c


def _modal_dense_transfer(lam: np.ndarray, cm: np.ndarray, b: np.ndarray,
                          omega: np.ndarray) -> np.ndarray:
    """Q(ω) = (Λ − ω²I + iωC_m)⁻¹ b for many ω (n,) [rad/s] → (n, m, M).

    Complex modes of the first-order form A = [[0, I], [−Λ, −C_m]] (one eigendecomposition per
    speed; docs/solvers.md §3): (iωI − A)⁻¹ = V diag(1/(iω − λ)) V⁻¹, so
    Q = V_top diag(1/(iω − λ)) (V⁻¹)_{:, m:} b. Used beyond 40 distinct |ω| (below, batched
    dense m × m solves are cheaper); checked against one dense solve at the largest |ω|; if the
    eigenvectors are too ill-conditioned (near-defective crossing, relative error > 1e-8) the
    dense solves are used instead.
    """
    m = lam.size
    nm = b.shape[1]
    if m == 0 or omega.size == 0:
        return np.zeros((omega.size, m, nm), complex)
    uniq, inv = np.unique(np.abs(omega), return_inverse=True)
    ok = False
    # flop estimate: eigendecomposition of the 2m state matrix ≈ 100 m³ against ≈ 3 m³ per
    # dense complex solve: complex modes pay off beyond ~40 distinct frequencies
    if uniq.size > 40:
        try:
            a = np.block([[np.zeros((m, m)), np.eye(m)], [-np.diag(lam), -cm]])
            ev, v = np.linalg.eig(a)
            right = np.linalg.solve(v, np.vstack([np.zeros_like(b), b]))   # V⁻¹ [0; b]
            top = v[:m]
            w0 = float(omega[np.argmax(np.abs(omega))])
            ref = np.linalg.solve(np.diag(lam - w0**2) + 1j * w0 * cm, b)
            test = top @ (right / (1j * w0 - ev)[:, None])
            ok = bool(np.all(np.isfinite(test))) and (
                np.abs(test - ref).max() <= 1e-8 * max(np.abs(ref).max(), 1e-300))
        except np.linalg.LinAlgError:
            ok = False
    if ok:
        d = 1.0 / (1j * omega[:, None] - ev[None])                   # (n, 2m)
        x = (d[:, :, None] * right[None]).transpose(1, 0, 2).reshape(2 * m, -1)
        return (top @ x).reshape(m, omega.size, nm).transpose(1, 0, 2)
    qu = np.empty((uniq.size, m, nm), complex)
    step = max(1, int(1e8 // (16 * m * m)))                           # batch of dense solves
    eye = np.eye(m)
    for i0 in range(0, uniq.size, step):
        w_ = uniq[i0:i0 + step, None, None]
        z = np.diag(lam)[None] - w_**2 * eye + 1j * w_ * cm
        qu[i0:i0 + step] = np.linalg.solve(z, np.broadcast_to(b, (z.shape[0],) + b.shape))
    q = qu[inv]
    neg = omega < 0
    q[neg] = np.conj(q[neg])
    return q


def _damping_low_rank(system):
    """(S, U, W) with C = S + U W Uᵀ from ``system.damping_low_rank`` when present and equal to
    ``system.damping`` (to 1e-12 of its largest entry), else None (C used as it is)."""
    factors = getattr(system, "damping_low_rank", None)
    if factors is None:
        return None
    s, u, w = factors
    c = sp.csr_matrix(system.damping)
    gap = sp.csr_matrix(s + u @ sp.csr_matrix(w) @ u.T - c)
    scale = abs(c).max() if c.nnz else 0.0
    if gap.nnz and abs(gap).max() > 1e-12 * max(scale, 1e-300):
        return None
    return factors


def receptances(system, omega: np.ndarray, outputs: Sequence[OutputOperator],
                method: str = "modal", basis: ModalBasis | None = None,
                shaft_speeds: Mapping[str, float] | None = None,
                static: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Mesh and output receptances at angular frequencies ``omega`` (…,) [rad/s].

    Returns H = D Z(ω)⁻¹ Dᵀ (…, M, M) [m/N] and G = (A + iωB) Z(ω)⁻¹ Dᵀ (…, R, M) [output/N],
    R the stacked rows of ``outputs``. ``shaft_speeds``: Ω_s [rad/s] for the gyroscopic terms
    (one speed point). ``static``: precomputed K̄⁺Dᵀ (direct method, ω = 0). The direct
    method factorises the sparse part A of Z(ω) only when the damping comes as C = S + U W Uᵀ
    (``system.damping_low_rank``, relative-mass shaft damping, dense over a shaft) and applies
    the Woodbury identity Z⁻¹ = A⁻¹ − A⁻¹U ((iωW)⁻¹ + Uᵀ A⁻¹ U)⁻¹ Uᵀ A⁻¹.
    """
    omega = np.asarray(omega, float)
    d = sp.csr_matrix(system.mesh_vectors)
    nm, n = d.shape
    a, bv = output_stack(outputs, n)
    if method == "modal":
        if basis is None:
            raise ValueError("method='modal' needs a ModalBasis")
        b = basis.mesh_modal
        lam = basis.omega**2
        cm = modal_damping(basis, shaft_speeds)
        w = omega[..., None]
        if cm is None:
            s = lam - w**2 + 2j * basis.damping_ratios * basis.omega * w      # (…, m)
            q = b / s[..., None]                                              # (…, m, M)
        else:
            q = _modal_dense_transfer(lam, cm, b, omega.ravel())
            q = q.reshape(omega.shape + b.shape)
        h = np.einsum("jm,...jn->...mn", b, q) + d @ basis.residual
        aphi = a @ basis.shapes
        g = aphi @ q + (a @ basis.residual)
        if bv.nnz:
            bphi = bv @ basis.shapes
            g = g + 1j * omega[..., None, None] * (bphi @ q + bv @ basis.residual)
        return h, g
    if method != "direct":
        raise ValueError(f"method must be 'modal' or 'direct', got {method!r}")
    k = sp.csc_matrix(system.stiffness)
    mm = sp.csc_matrix(system.mass)
    low_rank = _damping_low_rank(system)
    c = sp.csc_matrix(system.damping if low_rank is None else low_rank[0])
    for name, om in (shaft_speeds or {}).items():
        c = c + float(om) * sp.csc_matrix(system.gyroscopic[name])
    dt = d.toarray().T
    if low_rank is not None:
        lr_u = low_rank[1].toarray()
        lr_winv = np.linalg.inv(low_rank[2])
    if static is None:
        static = static_pinv(system, dt)
    flat = omega.ravel()
    h = np.empty(flat.shape + (nm, nm), complex)
    g = np.empty(flat.shape + (a.shape[0], nm), complex)
    cache: dict[float, np.ndarray] = {}
    for i, om in enumerate(flat):
        key = abs(float(om))
        if key not in cache:
            if key == 0.0:
                u = static.astype(complex)
            else:
                z = sp.csc_matrix(k - key**2 * mm + 1j * key * c)
                try:
                    lu = spla.splu(z)
                except RuntimeError as err:
                    raise SolverTrouble(f"Z(ω) singular at ω = {key:.6g} rad/s: {err}") from err
                if low_rank is None:
                    u = lu.solve(dt.astype(complex))
                else:  # Woodbury: Z = A + iω U W Uᵀ, A sparse
                    both = lu.solve(np.hstack([dt, lr_u]).astype(complex))
                    au, ab = both[:, dt.shape[1]:], both[:, :dt.shape[1]]
                    cap = lr_winv / (1j * key) + lr_u.T @ au
                    u = ab - au @ np.linalg.solve(cap, lr_u.T @ ab)
            cache[key] = u
        u = cache[key] if om >= 0 else np.conj(cache[key])
        h[i] = d @ u
        g[i] = a @ u + 1j * om * (bv @ u)
    return h.reshape(omega.shape + (nm, nm)), g.reshape(omega.shape + (a.shape[0], nm))


# ---------------------------------------------------------------------------- solve


def _check_meshes(system, meshes: Sequence[MeshExcitation]) -> None:
    d = sp.csr_matrix(system.mesh_vectors)
    if len(meshes) != d.shape[0]:
        raise ValueError(f"{len(meshes)} mesh excitation(s) for {d.shape[0]} mesh(es)")
    kbar = np.asarray(system.mesh_stiffness, float)
    for i, me in enumerate(meshes):
        row = d[i].toarray().ravel()
        if me.vector.shape != row.shape or not np.allclose(me.vector, row, rtol=1e-9,
                                                           atol=1e-12 * np.abs(row).max()):
            raise ValueError(f"mesh {i} ({me.name}): vector differs from system.mesh_vectors")
        if abs(me.mean_stiffness - kbar[i]) > 1e-9 * kbar[i]:
            raise ValueError(f"mesh {i} ({me.name}): K_0 = {me.mean_stiffness:.6g} N/m differs "
                             f"from the mean stiffness in K̄, {kbar[i]:.6g} N/m")


def _lines(groups: LineGroups, x: np.ndarray) -> np.ndarray:
    """Sum lattice-point two-sided coefficients (…, P) into one-sided lines (…, n_line)."""
    out = np.empty(x.shape[:-1] + (groups.n_line,), complex)
    for i, mem in enumerate(groups.members):
        v = x[..., mem].sum(axis=-1)
        out[..., i] = v.real if groups.relative_frequency[i] == 0 else 2.0 * v
    return out


def assemble_response(prob: ReducedProblem, y: np.ndarray, y_out: np.ndarray,
                      mesh_frequencies: np.ndarray, outputs: Sequence[OutputOperator],
                      method: str, offset: np.ndarray | None = None,
                      diagnostics: dict | None = None,
                      meshes: Sequence[MeshExcitation] = ()) -> Response:
    """Lines from the DTE lattice coefficients y (n_s, P·M) [m] and the output coefficients
    y_out (n_s, P, R) at every lattice point; ``offset`` (R,) adds a constant to the 0 Hz line;
    ``meshes`` give the mesh damping of the viscous mesh-force part (none when empty).
    """
    lat, groups = prob.lattice, prob.groups
    ns = y.shape[0]
    nm = prob.n_row
    yy = y.reshape(ns, lat.size, nm)
    rel = y - prob.ste[None]
    force = (prob.mean_stiffness[None, None] * rel.reshape(ns, lat.size, nm)
             + apply_coupling(prob, rel).reshape(ns, lat.size, nm))
    origin = lat.origin
    force[:, origin, :] += prob.loads[None]
    dte = _lines(groups, np.moveaxis(yy, 1, 2))
    mf = _lines(groups, np.moveaxis(force, 1, 2))
    out_lines = _lines(groups, np.moveaxis(y_out, 1, 2))
    zero = int(np.flatnonzero(groups.relative_frequency == 0)[0])
    if offset is not None:
        out_lines[:, :, zero] += offset[None]
    res = {}
    r0 = 0
    for o in outputs:
        res[o.name] = out_lines[:, r0:r0 + o.n_rows]
        r0 += o.n_rows
    fe = np.atleast_2d(mesh_frequencies)
    freqs = fe[:, :1] * groups.relative_frequency[None]
    mf = mf + mesh_damping_force(meshes, freqs, dte)
    return line_response(prob, freqs, fe, dte, mf, res, method, diagnostics)


def line_response(prob: ReducedProblem, freqs, fe, dte, mf, outputs, method,
                  diagnostics) -> Response:
    """:class:`Response` of the lines of ``prob`` (orders and members from its groups)."""
    lat, groups = prob.lattice, prob.groups
    ns = freqs.shape[0]
    nm = lat.n_mesh
    return Response(freqs, groups.orders[:, :nm], tuple(lat.points[m] for m in groups.members),
                    fe, dte, mf, outputs, np.ones(ns, bool), ("",) * ns, method,
                    lat.harmonics, diagnostics or {}, groups.orders[:, nm:], lat.shafts,
                    lat.shaft_harmonics)


def static_offset(system, meshes, static_load, outputs, rigid) -> np.ndarray | None:
    """Outputs A δ (n_out,) [output units] of the static deflection δ = K̄⁺ (F − Dᵀ W)
    (:func:`static_pinv`, M-orthogonal to the rigid modes ``rigid``) under the static load
    F = ``static_load`` (n_dof,) [N, N·m] less the mean mesh loads W_m [N]
    (:meth:`MeshExcitation.load`): the offset of the 0 Hz line. None when ``static_load`` is
    None."""
    if static_load is None:
        return None
    d = sp.csr_matrix(system.mesh_vectors).toarray()
    w = np.array([me.load() for me in meshes])
    delta = static_pinv(system, np.asarray(static_load, float) - d.T @ w, rigid)
    a, _ = output_stack(outputs, d.shape[1])
    return a @ delta


def _speed_chunks(n_speed: int, size_per_speed: int, budget_bytes: float = 2e8):
    step = max(1, int(budget_bytes // max(size_per_speed * 16, 1)))
    for start in range(0, n_speed, step):
        yield slice(start, min(n_speed, start + step))


def lattice_omegas(prob: ReducedProblem, mesh_frequencies: np.ndarray) -> np.ndarray:
    """Angular frequency of every lattice point at every speed (n_s, P) [rad/s]."""
    return 2.0 * np.pi * prob.lattice.frequencies(prob.base_frequencies(mesh_frequencies))


def _mirror(half: np.ndarray) -> np.ndarray:
    """Full lattice (axis 1, P points) from the points c…P−1 (c the origin): x_{−k} = conj x_k
    (real system matrices and real outputs)."""
    return np.concatenate([np.conj(half[:, :0:-1]), half], axis=1)


def _modal_lattice(prob: ReducedProblem, om: np.ndarray, basis: ModalBasis, a, bv,
                   mesh_vectors):
    """Diagonal modal damping, no gyroscopics: H on the lattice and the output map, computed on
    the half lattice (conjugate symmetry), vectorised over speeds (2-D BLAS products)."""
    c = prob.lattice.size // 2
    oh = om[:, c:]                                                    # (n_s, P_h)
    ns, ph = oh.shape
    b = basis.mesh_modal
    m, nm = b.shape
    re = basis.omega**2 - oh[..., None] ** 2
    im = (2.0 * basis.damping_ratios * basis.omega) * oh[..., None]
    den = re * re + im * im
    inv_re = (re / den).reshape(ns * ph, m)               # 1 / (ω_j² − ω² + 2iζω_jω) = re − i im
    inv_im = (im / den).reshape(ns * ph, m)
    bb = np.einsum("jm,jn->jmn", b, b).reshape(m, nm * nm)
    hres = np.asarray(mesh_vectors @ basis.residual)
    h = ((inv_re @ bb) - 1j * (inv_im @ bb)).reshape(ns, ph, nm, nm) + hres
    aphi = np.asarray(a @ basis.shapes)
    ares = np.asarray(a @ basis.residual)
    has_v = bv.nnz > 0
    bphi = np.asarray(bv @ basis.shapes) if has_v else None
    bres = np.asarray(bv @ basis.residual) if has_v else None

    def out_fn(w: np.ndarray) -> np.ndarray:
        wh = w.reshape(ns, prob.lattice.size, nm)[:, c:].reshape(ns * ph, nm)
        eta = (wh @ b.T) * (inv_re - 1j * inv_im)                     # (n_s·P_h, m)
        y = eta @ aphi.T + wh @ ares.T
        if has_v:
            y = y + 1j * oh.reshape(-1, 1) * (eta @ bphi.T + wh @ bres.T)
        return _mirror(y.reshape(ns, ph, -1))

    return _mirror(h), out_fn


def point_receptances(system, prob: ReducedProblem, mesh_frequencies: np.ndarray,
                      outputs: Sequence[OutputOperator], method: str, basis: ModalBasis | None,
                      shaft_speeds: Mapping[str, np.ndarray] | None, static=None):
    """H (n_s, P, M, M) [m/N] on the lattice and a map w ↦ output coefficients (n_s, P, R)
    from the mesh-force coefficients w = f − T y (n_s, P·M) [N]."""
    om = lattice_omegas(prob, mesh_frequencies)
    om[np.abs(om) < 1e-9 * max(np.abs(om).max(), 1e-300)] = 0.0
    per_speed = method == "direct" or bool(shaft_speeds) or (
        basis is not None and basis.damping_matrix is not None)
    if not per_speed:
        a, bv = output_stack(outputs, system.mass.shape[0])
        return _modal_lattice(prob, om, basis, a, bv, sp.csr_matrix(system.mesh_vectors))
    hs, gs = [], []
    for i in range(om.shape[0]):
        sp_i = {k: float(np.asarray(v).ravel()[i]) for k, v in (shaft_speeds or {}).items()}
        h, g = receptances(system, om[i], outputs, method, basis, sp_i, static)
        hs.append(h)
        gs.append(g)
    g = np.stack(gs)
    nm = prob.n_row

    def out_fn(w: np.ndarray) -> np.ndarray:
        return np.einsum("sprm,spm->spr", g, w.reshape(w.shape[0], -1, nm))

    return np.stack(hs), out_fn


def _real_coupling(prob: ReducedProblem):
    """Speed-independent pieces of the real reduction (see :func:`solve_reduced`): T Q on the
    rows of the half lattice, Q on those rows, and the index sets."""
    p, nm = prob.lattice.size, prob.n_row
    n = p * nm
    c = p // 2
    zero = np.arange(c * nm, (c + 1) * nm)
    pos = np.arange((c + 1) * nm, n)
    neg = (p - 1 - pos // nm) * nm + pos % nm
    rows = np.concatenate([zero, pos])
    q = np.zeros((n, n), complex)                  # y = Q z, z = (y_0, Re y_+, Im y_+)
    q[zero, np.arange(nm)] = 1.0
    k = pos.size
    q[pos, nm + np.arange(k)] = 1.0
    q[pos, nm + k + np.arange(k)] = 1j
    q[neg, nm + np.arange(k)] = 1.0
    q[neg, nm + k + np.arange(k)] = -1j
    tq = np.asarray((sp.csr_matrix(q).T @ sp.csr_matrix(prob.coupling[rows]).T).T.toarray())
    return dict(c=c, zero=zero, pos=pos, neg=neg, rows=rows, q_rows=q[rows],
                tq=tq.reshape(p - c, nm, n))


def _sparse_pattern(prob: ReducedProblem):
    """COO pattern of I + blockdiag(H) T: for each nonzero T[(p, b), col] and each mesh m an
    entry ((p, m), col) of value H[p, m, b] T[(p, b), col], plus the identity."""
    t = sp.coo_matrix(prob.coupling)
    nm = prob.n_row
    n = prob.lattice.size * nm
    pt, bt = t.row // nm, t.row % nm
    rows = np.concatenate([pt * nm + m for m in range(nm)] + [np.arange(n)])
    cols = np.concatenate([t.col] * nm + [np.arange(n)])
    return dict(pt=pt, bt=bt, val=t.data, rows=rows, cols=cols)


def _solve_sparse(prob: ReducedProblem, h: np.ndarray) -> np.ndarray:
    ns, p, nm, _ = h.shape
    n = p * nm
    pat = prob.__dict__.get("_sparse")
    if pat is None:
        pat = _sparse_pattern(prob)
        object.__setattr__(prob, "_sparse", pat)
    pt, bt = pat["pt"], pat["bt"]
    data = np.concatenate([h[:, pt, m, bt] * pat["val"] for m in range(nm)]
                          + [np.ones((ns, n))], axis=1)
    hf = np.einsum("spab,pb->spa", h, prob.forcing.reshape(p, nm)).reshape(ns, n)
    y = np.empty((ns, n), complex)
    bad = []
    for i in range(ns):
        a = sp.csc_matrix((data[i], (pat["rows"], pat["cols"])), shape=(n, n))
        try:
            y[i] = spla.splu(a).solve(hf[i])
        except RuntimeError:
            bad.append(i)
    if bad:
        raise SolverTrouble(f"reduced harmonic-balance matrix singular at speed index(es) {bad}")
    return y


def solve_reduced(prob: ReducedProblem, h: np.ndarray, dense_limit: int = 160) -> np.ndarray:
    """Solve (I + blockdiag(H) T) y = blockdiag(H) f for every speed, y (n_s, P·M) [m].

    The lattice coefficients obey y_{−k} = conj(y_k), so the complex system is reduced to a
    real one of size P·M on z = (y_0, Re y_k, Im y_k) for the half lattice k > 0
    (lexicographic), y = Q z: the rows of the half lattice of (Q + blockdiag(H) T Q) z = H f,
    real and imaginary parts (the imaginary part of the k = 0 rows vanishes identically); about
    4× fewer operations than the complex LU. Raises SolverTrouble naming the speed indices
    where the reduced matrix is singular or the result is not finite.

    Above ``dense_limit`` unknowns (two or more meshes) the matrix is sparse (T holds a few
    Toeplitz bands along each mesh axis of the lattice): one sparse LU (SuperLU, COLAMD) per
    speed instead, several times cheaper than the dense real LU.
    """
    ns, p, nm, _ = h.shape
    n = p * nm
    if n > dense_limit:
        y = _solve_sparse(prob, h)
        if not np.all(np.isfinite(y)):
            bad = np.flatnonzero(~np.all(np.isfinite(y), axis=1)).tolist()
            raise SolverTrouble(f"reduced harmonic balance gave non-finite values at speed "
                                f"index(es) {bad}")
        return y
    rc = prob.__dict__.get("_real")
    if rc is None:
        rc = _real_coupling(prob)
        object.__setattr__(prob, "_real", rc)
    c, zero, pos, neg, rows = rc["c"], rc["zero"], rc["pos"], rc["neg"], rc["rows"]
    hr = h[:, c:]                                                    # (n_s, P−c, M, M)
    hf = np.einsum("spab,pb->spa", hr, prob.forcing.reshape(p, nm)[c:]).reshape(ns, -1)
    tq = rc["tq"]
    ar = np.empty((ns, p - c, nm, n), complex)
    for i in range(nm):                                              # M ≤ a few: tiny loop
        ar[:, :, i] = sum(hr[:, :, i, j, None] * tq[None, :, j] for j in range(nm))
    ar = ar.reshape(ns, rows.size, n) + rc["q_rows"][None]
    real = np.concatenate([ar.real, ar[:, nm:].imag], axis=1)
    rhs = np.concatenate([hf.real, hf[:, nm:].imag], axis=1)
    try:
        z = np.linalg.solve(real, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:
        bad = []
        for i in range(ns):
            try:
                np.linalg.solve(real[i], rhs[i])
            except np.linalg.LinAlgError:
                bad.append(i)
        raise SolverTrouble(f"reduced harmonic-balance matrix singular at speed index(es) "
                            f"{bad}") from None
    if not np.all(np.isfinite(z)):
        bad = np.flatnonzero(~np.all(np.isfinite(z), axis=1)).tolist()
        raise SolverTrouble(f"reduced harmonic balance gave non-finite values at speed "
                            f"index(es) {bad}")
    y = np.empty((ns, n), complex)
    k = pos.size
    y[:, zero] = z[:, :nm]
    y[:, pos] = z[:, nm:nm + k] + 1j * z[:, nm + k:]
    y[:, neg] = np.conj(y[:, pos])
    return y


def prepare(system, meshes: Sequence[MeshExcitation], mesh_frequencies, harmonics: int,
            basis: ModalBasis | None, method: str, shaft_harmonics: int | None = None):
    """Checks and speed-independent set-up shared by the lattice solvers: returns
    (fe (n_speed, n_dimension) [Hz], ReducedProblem, basis, K̄⁺Dᵀ or None)."""
    dims = row_dimensions(meshes)
    fe = as_speed_mesh(mesh_frequencies, int(dims.max()) + 1 if dims.size else 0)
    if method not in ("modal", "direct"):
        raise ValueError(f"method must be 'modal' or 'direct', got {method!r}")
    _check_meshes(system, meshes)
    ratios = mesh_frequency_ratios(fe)
    prob = reduced_problem(meshes, ratios, harmonics, shaft_harmonics)
    if method == "modal" and basis is None:
        basis = modal_basis(system)
    static = None
    if method == "direct":
        static = static_pinv(system, sp.csr_matrix(system.mesh_vectors).toarray().T,
                             basis.rigid if basis is not None else None)
    return fe, prob, basis, static


def receptance_chunks(system, prob: ReducedProblem, fe: np.ndarray,
                      outputs: Sequence[OutputOperator], method: str,
                      basis: ModalBasis | None, shaft_speeds, static,
                      budget_bytes: float = 2e8):
    """Yield (speed slice, H, output map) over chunks of speeds (memory ≤ ~``budget_bytes``;
    see :func:`point_receptances`)."""
    nm = prob.n_row
    n_rows = sum(o.n_rows for o in outputs)
    size = prob.lattice.size * nm * (prob.lattice.size * nm + n_rows + 8) + 1
    if basis is not None:
        size += prob.lattice.size * basis.n_modes * nm
    for sl in _speed_chunks(fe.shape[0], size, budget_bytes):
        sub = {k: np.asarray(v).ravel()[sl] for k, v in (shaft_speeds or {}).items()}
        h, g = point_receptances(system, prob, fe[sl], outputs, method, basis, sub, static)
        yield sl, h, g


def solve_harmonic_balance(
    system,
    meshes: Sequence[MeshExcitation],
    mesh_frequencies: np.ndarray,
    outputs: Sequence[OutputOperator] = (),
    harmonics: int = DEFAULT_HARMONICS,
    basis: ModalBasis | None = None,
    method: str = "modal",
    shaft_speeds: Mapping[str, np.ndarray] | None = None,
    static_load: np.ndarray | None = None,
    stability: str = "monodromy",
    on_unstable: str = "nan",
    shaft_harmonics: int | None = None,
) -> Response:
    """Steady-state periodic response by the reduced harmonic balance (docs/solvers.md §2).

    Parameters
    ----------
    system : :class:`~pipeline.dynamics.model.LinearSystem` or ``pipeline.fem.SystemMatrices``
    meshes : one :class:`MeshExcitation` per row of ``system.mesh_vectors`` (several rows of
        one lattice dimension for a mesh distributed over the face width)
    mesh_frequencies : fe_d [Hz] of each lattice dimension, shape (n_speed, n_dimension) (or
        (n_dimension,) for one speed, or (n_speed,) for one mesh); ratios fe_d/fe_0 must be
        the same at every speed
    outputs : :class:`OutputOperator` list (displacements, bearing loads, …)
    harmonics : N, |k_m| ≤ N per mesh (default 6)
    basis : modal basis (method "modal"); None builds :func:`modal_basis` with all modes
    method : "modal" (default) or "direct" (sparse solves of Z(ω), physical C(Ω))
    shaft_speeds : Ω_s [rad/s] per shaft name, each (n_speed,), for the gyroscopic terms
    static_load : applied load F (n_dof,) [N, N·m]; adds Δ = K̄⁺(F − Σ W_m D_mᵀ) to the 0 Hz
        line of the outputs (docs/equations.md §2; the mean bearing loads then balance F)
    stability : "monodromy" (default: Magnus Floquet monodromy of the reduced modal system at
        every speed, :func:`pipeline.dynamics.stability.check_stability`), "screen"
        (first-order screen, DOP853 Floquet at flagged speeds; misses higher-order tongues),
        "floquet" (DOP853 at every speed) or "none"
    on_unstable : "nan" (amplitudes at unstable speeds set to NaN), "raise" or "keep"
    shaft_harmonics : J, shaft orders |j_s| ≤ J kept around every mesh line for excitations
        with ``mesh_periods`` > 1 (pitch errors, runout: sidebands n·fe_m + j·f_s); None
        (default): every shaft order the excitation carries within |n| ≤ N; 0: none (the
        plain mesh lattice; lines at fractional mesh orders are then left out)

    Returns
    -------
    :class:`Response`; unstable speeds have ``stable`` False and a reason; the margin per
    speed is ``stability_margin``.
    """
    fe, prob, basis, static = prepare(system, meshes, mesh_frequencies, harmonics, basis,
                                      method, shaft_harmonics)
    y, yo = [], []
    for _sl, h, out_fn in receptance_chunks(system, prob, fe, outputs, method, basis,
                                            shaft_speeds, static):
        yc = solve_reduced(prob, h)
        y.append(yc)
        yo.append(out_fn(prob.forcing[None] - apply_coupling(prob, yc)))
    y = np.concatenate(y)
    g = np.concatenate(yo)
    return finish_response(system, meshes, prob, y, g, fe, outputs, f"harmonic_balance/{method}",
                           {"lattice_points": prob.lattice.size,
                            "collisions": len(prob.groups.collisions()),
                            "shaft_dimensions": prob.lattice.n_shaft},
                           basis, static_load, stability, on_unstable, shaft_speeds)


def finish_response(system, meshes: Sequence[MeshExcitation], prob: ReducedProblem,
                    y: np.ndarray, y_out: np.ndarray, fe: np.ndarray,
                    outputs: Sequence[OutputOperator], label: str, diagnostics: dict,
                    basis: ModalBasis | None, static_load: np.ndarray | None, stability: str,
                    on_unstable: str, shaft_speeds) -> Response:
    """The lines of a solved lattice (:func:`assemble_response`) with the static offset of
    ``static_load`` on the 0 Hz line, then the stability check ``stability`` ("none",
    "monodromy", "screen" or "floquet", see :func:`solve_harmonic_balance`)."""
    rigid = basis.rigid if basis is not None else None
    offset = static_offset(system, meshes, static_load, outputs, rigid)
    resp = assemble_response(prob, y, y_out, fe, outputs, label, offset, diagnostics, meshes)
    if stability == "none":
        return resp
    return mark_unstable(resp, system, meshes, basis, mode=stability, on_unstable=on_unstable,
                         shaft_speeds=shaft_speeds)
