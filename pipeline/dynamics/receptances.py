"""Mesh and output receptances of the mean system (docs/solvers.md §2, §3).

H(ω) = D Z(ω)⁻¹ Dᵀ [m/N] (n_row × n_row) and G(ω) = (A + iωB) Z(ω)⁻¹ Dᵀ [output/N] for the
outputs y = A q + B q̇, with Z(ω) = K̄ − ω²M + iωC(Ω) and C(Ω) = C + Σ_s Ω_s G_s
(docs/equations.md §1), from

* the modal basis of the mean system (``reduction="modal"``, docs/solvers.md §3): modal sums with
  diagonal damping 2ζ_jω_j, or with the projected damping and gyroscopic matrices through the
  complex modes of the modal state matrix, plus the static residual
  K̄⁺Dᵀ − Σ_kept φ_j b_jᵀ/ω_j²;
* sparse LU factors of Z(ω) per distinct |ω| (``reduction="direct"``), with the Woodbury identity
  when relative-mass shaft damping makes C dense over a shaft (C = S + U W Uᵀ); at ω = 0 K̄⁺Dᵀ,
  M-orthogonal to the rigid kinematic mode (docs/equations.md §2).

On a lattice (:func:`point_receptances`, :func:`receptance_chunks`) the receptances are taken
at every lattice point's ω_k [rad/s]; with real matrices x_{−k} = conj x_k, so the
diagonal-damping path computes half the lattice, and the per-speed path (projected damping,
gyroscopic terms, direct reduction) evaluates each distinct |ω| of a speed once
(:func:`_distinct_frequencies`: points of equal integer frequency |k·w| share it, e.g. 21
distinct among the 6,561 points of an 8-mesh lattice with mesh frequencies 3:2), maps H back to
the points and applies G group by group, conjugated for ω < 0 (the gyroscopic terms depend on
the speed, not on the point).

Long speed blocks with gyroscopic terms (:class:`LatticeModes`): every lattice frequency and
every shaft speed is proportional to one speed variable u (ω_k = κ_k u, Ω_s = ρ_s u; the mesh
frequencies are proportional to the input speed), so at one lattice point the modal dynamic
stiffness is a quadratic in u with speed-independent coefficients,

    Z_k(u) = Λ − ω_k² I + iω_k (C₀ + Σ_s Ω_s G_s) = u² P_k(1/u),
    P_k(ν) = ν² Λ + ν iκ_k C₀ + (iκ_k Σ_s ρ_s G_s − κ_k² I),

whose companion form (leading coefficient Λ, diagonal and invertible) is diagonalised once per
lattice point for the whole block: Z_k(u)⁻¹ b = V_top diag(1/(u − u² μ_j)) V⁻¹ [0; Λ⁻¹ b].
That is one complex eigendecomposition of size 2m per half-lattice point instead of one real one
per speed (the complex modes of the state matrix, :func:`_modal_dense_transfer`), and per speed
only products with the mesh participations and the output rows.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .model import ModalReduction, OutputOperator, output_stack, static_pinv
from .reduced_problem import ReducedProblem, lattice_omegas
from .result import SolverTrouble

__all__ = ["LatticeModes", "lattice_modes", "modal_damping", "point_receptances",
           "receptance_chunks", "receptances"]

#: lattice-point complex modes (:class:`LatticeModes`) when a call holds at least this many
#: speeds per half-lattice point (a complex eigendecomposition costs about three real ones) [1]
LATTICE_MODES_MIN_SPEEDS = 3.0
#: lattice points of one integer frequency |k·w| share one receptance evaluation when their
#: float |ω| agree to this fraction of the speed's largest |ω| [1]
FREQUENCY_GROUP_RTOL = 1e-9
#: relative error allowed between the complex-mode and a dense solve at the check speeds [1]
COMPLEX_MODES_TOLERANCE = 1e-8


def modal_damping(basis: ModalReduction, speeds: Mapping[str, float] | None) -> np.ndarray | None:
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
                reduction: str = "modal", basis: ModalReduction | None = None,
                shaft_speeds: Mapping[str, float] | None = None,
                static: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Mesh and output receptances at angular frequencies ``omega`` (…,) [rad/s].

    Returns H = D Z(ω)⁻¹ Dᵀ (…, M, M) [m/N] and G = (A + iωB) Z(ω)⁻¹ Dᵀ (…, R, M) [output/N],
    R the stacked rows of ``outputs``. ``shaft_speeds``: Ω_s [rad/s] for the gyroscopic terms
    (one speed point). ``static``: precomputed K̄⁺Dᵀ (direct reduction, ω = 0). The direct
    reduction factorises the sparse part A of Z(ω) only when the damping comes as C = S + U W Uᵀ
    (``system.damping_low_rank``, relative-mass shaft damping, dense over a shaft) and applies
    the Woodbury identity Z⁻¹ = A⁻¹ − A⁻¹U ((iωW)⁻¹ + Uᵀ A⁻¹ U)⁻¹ Uᵀ A⁻¹.
    """
    omega = np.asarray(omega, float)
    d = sp.csr_matrix(system.mesh_vectors)
    nm, n = d.shape
    a, bv = output_stack(outputs, n)
    if reduction == "modal":
        if basis is None:
            raise ValueError("reduction='modal' needs a ModalReduction")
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
    if reduction != "direct":
        raise ValueError(f"reduction must be 'modal' or 'direct', got {reduction!r}")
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


def _mirror(half: np.ndarray) -> np.ndarray:
    """Full lattice (axis 1, P points) from the points c…P−1 (c the origin): x_{−k} = conj x_k
    (real system matrices and real outputs)."""
    return np.concatenate([np.conj(half[:, :0:-1]), half], axis=1)


def _modal_lattice(prob: ReducedProblem, om: np.ndarray, basis: ModalReduction, a, bv,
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


@dataclass(frozen=True, eq=False)
class LatticeModes:
    """Complex modes of the modal dynamic stiffness at every half-lattice point for speeds
    whose lattice frequencies and shaft speeds are proportional to one speed variable u [rad/s]
    (module docstring): Z_k(u)⁻¹ b = Σ_j e_kj d_kj(u) f_kjᵀ with d_kj = 1/(u − u² μ_kj).

    kappa : κ_k = ω_k/u (K,) [1] of the half lattice (points c…P−1); rho : ρ_s = Ω_s/u [1]
    mu : μ_kj (K, J = 2m) [1/(rad/s)]; the origin and other 0 Hz points (``static``) have
        d = 1 on their first m columns and 0 on the others (Z = Λ there)
    mesh : bᵀ e_kj (K, M, J) [1/√kg …]; force : f_kjᵀ (K, J, M) [1/√kg …]
    rows : the distinct output rows on the modes (:func:`_output_rows`) times e_kj
        (K, R_u, J)
    dense : half-lattice points whose eigenvectors failed the check (dense solves there)
    out_rows : the output rows on the modes the ``rows`` were formed with (R_u × m)
    checked : speeds u [rad/s] at which every point not in ``dense`` passed the check
    """

    kappa: np.ndarray
    rho: dict
    mu: np.ndarray
    static: np.ndarray
    mesh: np.ndarray
    force: np.ndarray
    rows: np.ndarray
    dense: np.ndarray
    out_rows: np.ndarray
    checked: tuple[float, ...] = ()

    def matches(self, kappa: np.ndarray, rho: Mapping[str, float], out_rows) -> bool:
        """True when these modes are those of the ratios ``kappa``, ``rho`` (to 1e-12) and the
        output rows ``out_rows``."""
        return (kappa.shape == self.kappa.shape
                and out_rows.shape == self.out_rows.shape
                and np.array_equal(out_rows, self.out_rows)
                and np.allclose(kappa, self.kappa, rtol=1e-12, atol=0.0)
                and set(rho) == set(self.rho)
                and all(np.isclose(rho[k], self.rho[k], rtol=1e-12, atol=0.0) for k in rho))


def _proportional(om_half: np.ndarray, shaft_speeds: Mapping[str, np.ndarray] | None):
    """(u (n_s,), κ (K,), ρ {shaft: Ω_s/u}) when every lattice frequency and shaft speed is
    proportional to u = the largest |ω| of the half lattice at each speed (to 1e-12), else
    None."""
    u = np.abs(om_half).max(axis=1)
    if u.size == 0 or not np.all(u > 0):
        return None
    ratio = om_half / u[:, None]
    kappa = ratio[int(np.argmax(u))]
    if not np.allclose(ratio, kappa[None], rtol=1e-12, atol=1e-12):
        return None
    rho = {}
    for name, v in (shaft_speeds or {}).items():
        r = np.asarray(v, float).ravel() / u
        if not np.allclose(r, r[-1], rtol=1e-12, atol=0.0):
            return None
        rho[name] = float(r[int(np.argmax(u))])
    return u, kappa, rho


def _failed_points(basis: ModalReduction, modes: LatticeModes, check_u) -> list[int]:
    """Half-lattice points of ``modes`` (not static, not already dense) whose complex-mode
    receptances [bᵀ; S Φ] Z_k(u)⁻¹ b differ from a dense solve by more than
    :data:`COMPLEX_MODES_TOLERANCE` of the largest entry at one of the speeds ``check_u``
    [rad/s] (or are not finite)."""
    b = basis.mesh_modal
    m = b.shape[0]
    lam = basis.omega**2
    c0 = (np.diag(2.0 * basis.damping_ratios * basis.omega) if basis.damping_matrix is None
          else np.asarray(basis.damping_matrix, float))
    g = _gyroscopic_sum(basis, modes.rho)
    left = np.vstack([b.T, modes.out_rows])
    failed = []
    for k, kap in enumerate(modes.kappa):
        if modes.static[k] or k in modes.dense:
            continue
        ok = True
        for u in check_u:
            z = np.diag(lam) + 1j * kap * u * c0 + u**2 * (1j * kap * g - kap**2 * np.eye(m))
            ref = left @ np.linalg.solve(z, b)
            d = 1.0 / (u - u**2 * modes.mu[k])
            test = np.vstack([(modes.mesh[k] * d) @ modes.force[k],
                              (modes.rows[k] * d) @ modes.force[k]])
            ok = ok and bool(np.all(np.isfinite(test))) and (
                np.abs(test - ref).max()
                <= COMPLEX_MODES_TOLERANCE * max(np.abs(ref).max(), 1e-300))
        if not ok:
            failed.append(k)
    return failed


def lattice_modes(basis: ModalReduction, kappa: np.ndarray, rho: Mapping[str, float],
                  out_rows: np.ndarray, check_u: np.ndarray) -> LatticeModes:
    """:class:`LatticeModes` of ``basis`` for the lattice ratios ``kappa`` (K,) and shaft-speed
    ratios ``rho``; ``out_rows`` the output rows on the modes (R_u × m); each point's
    eigenvectors are checked against a dense solve at the speeds ``check_u`` [rad/s]
    (:func:`_failed_points`), else the point is solved densely per speed."""
    b = basis.mesh_modal
    m, nm = b.shape
    lam = basis.omega**2
    c0 = (np.diag(2.0 * basis.damping_ratios * basis.omega) if basis.damping_matrix is None
          else np.asarray(basis.damping_matrix, float))
    g = _gyroscopic_sum(basis, rho)
    k_pts = kappa.size
    static = kappa == 0
    j = 2 * m
    mu = np.zeros((k_pts, j), complex)
    mesh = np.zeros((k_pts, nm, j), complex)
    force = np.zeros((k_pts, j, nm), complex)
    rows = np.zeros((k_pts, out_rows.shape[0], j), complex)
    dense = []
    zero_b = np.vstack([np.zeros_like(b), b / lam[:, None]])
    for k, kap in enumerate(kappa):
        if static[k]:                                 # Z = Λ: d = 1 on the first m columns
            force[k, :m] = (b / lam[:, None])
            mesh[k, :, :m] = b.T
            rows[k, :, :m] = out_rows
            continue
        a1 = 1j * kap * c0
        a2 = 1j * kap * g - kap**2 * np.eye(m)
        comp = np.block([[np.zeros((m, m)), np.eye(m)],
                         [-a2 / lam[:, None], -a1 / lam[:, None]]])
        try:
            ev, v = np.linalg.eig(comp)
            f = np.linalg.solve(v, zero_b)                           # V⁻¹ [0; Λ⁻¹ b]  (J, M)
        except np.linalg.LinAlgError:
            dense.append(k)
            continue
        top = v[:m]
        mu[k] = ev
        force[k] = f
        mesh[k] = b.T @ top
        rows[k] = out_rows @ top
    modes = LatticeModes(np.asarray(kappa, float), dict(rho), mu, static, mesh, force, rows,
                         np.asarray(dense, int), out_rows, tuple(float(u) for u in check_u))
    failed = _failed_points(basis, modes, check_u)
    if failed:
        modes = dataclasses.replace(modes, dense=np.union1d(modes.dense, failed).astype(int))
    return modes


def _output_rows(basis: ModalReduction, a, bv) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The distinct output row directions on the modes and how every row of A and B is made of
    them: (S Φ (R_u × m), index (n_A + n_B,), scale (n_A + n_B,)) with row i of [A; B] equal to
    scale_i × row index_i of S (index −1 and scale 0 for a zero row). Rows are one direction
    when their nonzero pattern is the same and their values divided by the first one are
    bitwise equal (bearing stiffness and damping rows of one DoF, the same stiffness row in two
    outputs), so the outputs are products with these R_u rows only."""
    rows = sp.vstack([sp.csr_matrix(a), sp.csr_matrix(bv)]).tocsr()
    rows.sort_indices()
    index = np.full(rows.shape[0], -1, int)
    scale = np.zeros(rows.shape[0])
    seen: dict[bytes, int] = {}
    reps, first = [], []
    for i in range(rows.shape[0]):
        lo, hi = rows.indptr[i], rows.indptr[i + 1]
        data = rows.data[lo:hi]
        nz = data != 0
        if not nz.any():
            continue
        idx, val = rows.indices[lo:hi][nz], data[nz]
        key = idx.tobytes() + (val / val[0]).tobytes()
        if key not in seen:
            seen[key] = len(reps)
            reps.append(i)
            first.append(val[0])
        index[i] = seen[key]
        scale[i] = val[0] / first[index[i]]
    out = np.asarray(rows[reps] @ basis.shapes) if reps else np.zeros((0, basis.n_modes))
    return out, index, scale


def _gyroscopic_sum(basis: ModalReduction, rho: Mapping[str, float]) -> np.ndarray:
    """Σ_s ρ_s Φᵀ G_s Φ (m × m) [1] over the shafts with a gyroscopic block."""
    g = np.zeros((basis.n_modes, basis.n_modes))
    for name, r in rho.items():
        if name in basis.gyroscopic and r != 0:
            g = g + r * basis.gyroscopic[name]
    return g


def _lattice_modes_receptances(prob: ReducedProblem, om: np.ndarray, basis: ModalReduction,
                               a, bv, mesh_vectors, modes: LatticeModes, u: np.ndarray):
    """H on the lattice and the output map from :class:`LatticeModes` (gyroscopic modal path of
    a long block), on the half lattice (conjugate symmetry)."""
    c = prob.lattice.size // 2
    oh = om[:, c:]
    ns, ph = oh.shape
    b = basis.mesh_modal
    m, nm = b.shape
    lam = basis.omega**2
    hres = np.asarray(mesh_vectors @ basis.residual)
    c0 = (np.diag(2.0 * basis.damping_ratios * basis.omega) if basis.damping_matrix is None
          else np.asarray(basis.damping_matrix, float))
    g = _gyroscopic_sum(basis, modes.rho)
    d = 1.0 / (u[:, None, None] - u[:, None, None] ** 2 * modes.mu[None])   # (n_s, K, J)
    d[:, modes.static] = 0.0
    d[:, modes.static, :m] = 1.0
    h = np.empty((ns, ph, nm, nm), complex)
    for k in range(ph):
        h[:, k] = (modes.mesh[k][None] * d[:, k, None, :]) @ modes.force[k]
    dense_q = {}
    for k in modes.dense:                              # points whose eigenvectors failed
        z = (np.diag(lam)[None] + (1j * oh[:, k, None, None]) * (c0[None] + u[:, None, None] * g)
             - oh[:, k, None, None] ** 2 * np.eye(m))
        q = np.linalg.solve(z, np.broadcast_to(b, (ns, m, nm)))
        dense_q[int(k)] = q
        h[:, k] = np.einsum("ja,sjc->sac", b, q)
    h = h + hres
    n_a = a.shape[0]
    out_rows, index, scale = _output_rows(basis, a, bv)
    ares = np.asarray(a @ basis.residual)
    bres = np.asarray(bv @ basis.residual) if bv.nnz else None
    pick = np.where(index >= 0, index, 0)

    def out_fn(w: np.ndarray) -> np.ndarray:
        wh = w.reshape(ns, prob.lattice.size, nm)[:, c:]                 # (n_s, K, M)
        y = np.empty((ns, ph, out_rows.shape[0]), complex)
        for k in range(ph):
            q = dense_q.get(k)
            if q is None:
                z = (wh[:, k] @ modes.force[k].T) * d[:, k]               # (n_s, J)
                y[:, k] = z @ modes.rows[k].T
            else:
                y[:, k] = np.einsum("sjc,sc->sj", q, wh[:, k]) @ out_rows.T
        full = y[..., pick] * scale                                       # rows of [A; B]
        out = full[..., :n_a] + wh @ ares.T
        if bres is not None:
            out = out + 1j * oh[..., None] * (full[..., n_a:] + wh @ bres.T)
        return _mirror(out)

    return _mirror(h), out_fn


def _block_lattice_modes(prob: ReducedProblem, om: np.ndarray, basis: ModalReduction, a, bv,
                         shaft_speeds, build: bool) -> tuple[LatticeModes, np.ndarray] | None:
    """(:class:`LatticeModes`, u (n_s,)) for speeds proportional to one variable u: the ones
    kept on ``basis`` from an earlier call when they match, else new ones when ``build``
    (kept on ``basis`` for the next chunks of the block); None otherwise."""
    kept = basis.__dict__.get("_lattice_modes")
    if kept is None and not build:
        return None
    c = prob.lattice.size // 2
    prop = _proportional(om[:, c:], shaft_speeds)
    if prop is None:
        return None
    u, kappa, rho = prop
    out_rows = _output_rows(basis, a, bv)[0]
    if kept is not None and kept.matches(kappa, rho, out_rows):
        new = [x for x in (float(u.min()), float(u.max()))
               if not min(kept.checked) <= x <= max(kept.checked)]
        if new:                                       # a chunk beyond the speeds checked
            failed = _failed_points(basis, kept, new)
            kept = dataclasses.replace(kept, dense=np.union1d(kept.dense, failed).astype(int),
                                       checked=kept.checked + tuple(new))
            object.__setattr__(basis, "_lattice_modes", kept)
        return kept, u
    if not build:
        return None
    modes = lattice_modes(basis, kappa, rho, out_rows, np.unique([u.min(), u.max()]))
    object.__setattr__(basis, "_lattice_modes", modes)
    return modes, u


def _distinct_frequencies(prob: ReducedProblem, om: np.ndarray):
    """Per speed, the distinct lattice frequencies: a list of (|ω_u| (U,) [rad/s], index u of
    every point (P,), ω_k < 0 (P,) bool) over the rows of ``om`` (n_s, P) [rad/s].

    With the lattice's integer weights (``prob.lattice.weights``, frequencies k·w in units of
    the common fundamental, :mod:`pipeline.dynamics.lattice`) the points are grouped by |k·w|,
    exactly and for every speed alike (ω_u the mean |ω| of the group's points), when the float
    |ω| of a group's points agree to :data:`FREQUENCY_GROUP_RTOL` of the speed's largest |ω|
    (float noise of the sums Σ_m k_m 2π fe_m and of the mesh frequencies themselves, whose
    ratios are rational only to round-off: 1.0e-12 of the largest |ω| on
    examples/large/study.yaml, which moves its lines by ≤ 2e-12 of the largest); otherwise, or
    without weights, by bitwise equal |ω|. A point and its mirror −k always share a group
    (ω_{−k} = −ω_k bitwise)."""
    weights = prob.lattice.weights
    mag = np.abs(om)
    if weights is not None:
        key = np.abs(prob.lattice.points @ np.asarray(weights, np.int64))
        _, inv_w, count = np.unique(key, return_inverse=True, return_counts=True)
        inv_w = inv_w.ravel()
    out = []
    for i in range(om.shape[0]):
        if weights is not None:
            freqs = np.bincount(inv_w, weights=mag[i], minlength=count.size) / count
            spread = np.abs(mag[i] - freqs[inv_w]).max(initial=0.0)
            if spread <= FREQUENCY_GROUP_RTOL * mag[i].max(initial=0.0):
                out.append((freqs, inv_w, om[i] < 0))
                continue
        freqs, inv = np.unique(mag[i], return_inverse=True)
        out.append((freqs, inv.ravel(), om[i] < 0))
    return out


def point_receptances(system, prob: ReducedProblem, mesh_frequencies: np.ndarray,
                      outputs: Sequence[OutputOperator], reduction: str,
                      basis: ModalReduction | None,
                      shaft_speeds: Mapping[str, np.ndarray] | None, static=None,
                      block_modes: bool = False):
    """H (n_s, P, M, M) [m/N] on the lattice and a map w ↦ output coefficients (n_s, P, R)
    from the mesh-force coefficients w = f − T y (n_s, P·M) [N]. ``block_modes``: build the
    lattice-point complex modes (:class:`LatticeModes`) for the gyroscopic modal path when
    the speeds allow it (a long block); modes built by an earlier call on ``basis`` for the
    same ratios are used whatever ``block_modes``."""
    om = lattice_omegas(prob, mesh_frequencies)
    om[np.abs(om) < 1e-9 * max(np.abs(om).max(), 1e-300)] = 0.0
    per_speed = reduction == "direct" or bool(shaft_speeds) or (
        basis is not None and basis.damping_matrix is not None)
    if not per_speed:
        a, bv = output_stack(outputs, system.mass.shape[0])
        return _modal_lattice(prob, om, basis, a, bv, sp.csr_matrix(system.mesh_vectors))
    if reduction == "modal" and basis is not None and basis.n_modes:
        a, bv = output_stack(outputs, system.mass.shape[0])
        found = _block_lattice_modes(prob, om, basis, a, bv, shaft_speeds, block_modes)
        if found is not None:
            return _lattice_modes_receptances(prob, om, basis, a, bv,
                                              sp.csr_matrix(system.mesh_vectors), *found)
    # per speed, the receptances at the distinct |ω| of the lattice only, mapped back to the
    # points (x(−ω) = conj x(ω)); the gyroscopic terms depend on the speed, not on the point
    hs, gs, groups = [], [], []
    for i, (freqs, inv, neg) in enumerate(_distinct_frequencies(prob, om)):
        sp_i = {k: float(np.asarray(v).ravel()[i]) for k, v in (shaft_speeds or {}).items()}
        h_u, g_u = receptances(system, freqs, outputs, reduction, basis, sp_i, static)
        h = h_u[inv]
        h[neg] = np.conj(h[neg])
        hs.append(h)
        gs.append(g_u)
        order = np.argsort(inv, kind="stable")                     # points grouped by |ω|
        groups.append((order, np.searchsorted(inv[order], np.arange(freqs.size + 1)),
                       neg[order]))
    nm = prob.n_row

    def out_fn(w: np.ndarray) -> np.ndarray:
        w = w.reshape(w.shape[0], -1, nm)
        y = np.empty(w.shape[:2] + (gs[0].shape[1] if gs else 0,), complex)
        for i, (order, bounds, neg) in enumerate(groups):
            ws = w[i, order]
            ws[neg] = np.conj(ws[neg])                             # G(−ω) w = conj(G conj w)
            ys = np.empty((ws.shape[0], y.shape[2]), complex)
            for u in range(bounds.size - 1):
                lo, hi = bounds[u], bounds[u + 1]
                np.matmul(ws[lo:hi], gs[i][u].T, out=ys[lo:hi])
            ys[neg] = np.conj(ys[neg])
            y[i, order] = ys
        return y

    return np.stack(hs), out_fn


def _speed_chunks(n_speed: int, size_per_speed: int, budget_bytes: float = 2e8):
    step = max(1, int(budget_bytes // max(size_per_speed * 16, 1)))
    for start in range(0, n_speed, step):
        yield slice(start, min(n_speed, start + step))


def receptance_chunks(system, prob: ReducedProblem, fe: np.ndarray,
                      outputs: Sequence[OutputOperator], reduction: str,
                      basis: ModalReduction | None, shaft_speeds, static,
                      budget_bytes: float = 2e8):
    """Yield (speed slice, H, output map) over chunks of speeds (memory ≤ ~``budget_bytes``;
    see :func:`point_receptances`)."""
    nm = prob.n_row
    n_rows = sum(o.n_rows for o in outputs)
    size = prob.lattice.size * nm * (prob.lattice.size * nm + n_rows + 8) + 1
    if basis is not None:
        size += prob.lattice.size * basis.n_modes * nm
    block = fe.shape[0] >= LATTICE_MODES_MIN_SPEEDS * (prob.lattice.size // 2 + 1)
    if block and reduction == "modal" and basis is not None and basis.n_modes and shaft_speeds:
        # built (or extended) once for every speed of the call, so the memory chunks below
        # find them checked at their speeds
        om = lattice_omegas(prob, fe)
        om[np.abs(om) < 1e-9 * max(np.abs(om).max(), 1e-300)] = 0.0
        _block_lattice_modes(prob, om, basis, *output_stack(outputs, system.mass.shape[0]),
                             shaft_speeds, True)
    for sl in _speed_chunks(fe.shape[0], size, budget_bytes):
        sub = {k: np.asarray(v).ravel()[sl] for k, v in (shaft_speeds or {}).items()}
        h, g = point_receptances(system, prob, fe[sl], outputs, reduction, basis, sub, static,
                                 block)
        yield sl, h, g
