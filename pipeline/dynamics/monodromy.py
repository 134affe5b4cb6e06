"""Parametric stability at every speed: Floquet monodromy of the reduced modal system.

The free vibrations of the linear time-periodic mesh system (docs/equations.md §1 with F = 0) in the
modes of the mean system kept for stability, η (m,),

    η̈ + C_m(Ω) η̇ + (Λ + b E(t) bᵀ) η = 0,   C_m(Ω) = Φᵀ C Φ + Σ_s Ω_s Φᵀ G_s Φ,

b = Φᵀ Dᵀ (m × n_mesh). The modes left out act quasi-statically through the residual mesh
flexibility r = D K̄⁺ Dᵀ − Σ_kept b_j b_jᵀ/ω_j² (n_mesh × n_mesh, the modal basis' static residual
plus the left-out modes above the kept ones): the parametric mesh force f = δk(t)(bᵀη − r f)
gives the effective fluctuation E(t) = (I + diag δk(t) r)⁻¹ diag δk(t) (one mesh:
δk/(1 + r δk), the fluctuation in series with the residual flexibility), δk_m(t) =
Re Σ_{n≥1} K_{m,n} e^{i n 2π fe_m t}.

With z = (η, η̇), ż = A(t) z, the monodromy Ψ = Z(T) over the common period T of the meshes has
the Floquet multipliers μ as eigenvalues; the Floquet exponents are s = ln μ / T. The
stability margin reported per speed is the largest growth rate

    g = max Re(s) / (2π fe_1) = ln max|μ| / (2π fe_1 T)   [1]

(fe_1 the first mesh's frequency): g < 0 free vibrations decay (a lightly damped mode j far
from any tongue gives g ≈ −ζ_j ω_j/(2π fe_1)); g > 0 they grow as e^{g 2π fe_1 t} and the
speed has no steady state. The speed is unstable when max|μ| > 1 + tol. The modes left out of
the monodromy are weakly coupled to the meshes: their exponents are taken as the mean-system
decay rates −ζ_j ω_j, so that μ and g estimate the whole system's, whatever the selection.

Ψ is computed by the fourth-order Magnus integrator with two Gauss–Legendre points
(Iserles & Nørsett, Phil. Trans. R. Soc. A 357 (1999) 983; Blanes, Casas, Oteo & Ros, Phys.
Rep. 470 (2009) 151) on n equal steps h:

    Ω_k = h/2 (A₁ + A₂) + (√3/12) h² [A₂, A₁],  A_i = A(t_k + c_i h), c_{1,2} = 1/2 ∓ √3/6,
    Ψ = exp(Ω_{n−1}) ⋯ exp(Ω_0),

exact for the constant part; A₁ − A₂ has only its lower-left block, so the commutator is
[[W Y, 0], [−C Y, −Y W]] with Y the difference of K W⁻¹ at the two points. The state is
scaled to (ω_j η_j, η̇_j) (a similarity: the same multipliers) so that ‖Ω_k‖ ~ h ω_top and the
exponentials need no squaring; they are batched over steps and speeds and the product is
formed by pairwise reduction. When the system is undamped and not gyroscopic, A(t) is
Hamiltonian and so is Ω_k: Ψ is symplectic to round-off (stable multipliers stay on the unit
circle).

Steps, with error control: the first steps per period of the fastest mesh resolve the highest
significant stiffness harmonic at ``steps_per_harmonic`` (0.5: the Gauss points sample each
harmonic; a stiffness with jumps has a 1/n tail of lines that need not be resolved one by one)
and the highest kept mode at ``steps_per_cycle`` (2), at least ``min_steps`` (8). The speeds
sharing modes and steps are one group; at four of them (the least stable, where the sign of g
is decided, and the group's first and last speed) the monodromy is formed again with half the
steps, and the group is accepted when |g_n − g_{n/2}| ≤ max(10⁻³ |g_n|, 10⁻⁷); otherwise its
steps are doubled (up to four times; a group that does not meet it is reported, never silently
kept). The difference is a conservative estimate of the error of g_n (for a fourth-order
method it is ≈ 15× the error). Measured: on the default study's ``designed`` case (two meshes,
65 spur periods per common period, 64 spur stiffness lines with a 1/n tail, 24 modes) 2,080
steps instead of the 12,480 of three steps per harmonic, 5× less time, g within 7e-9 of the
finer result (benchmarks/bench_stability.py, part 4);
against DOP853 (tests): fourth order, 7e-6 in max|μ| at 32 steps per fastest-mesh period on a
strongly unstable speed.

Modes kept (:func:`stability_modes`): a first-order tongue of modes i, j at h·fe ≈ f_i + f_j
needs ε_h √(ρ_i ρ_j)/4 > √(ζ_i ζ_j) (ε_h = |K_h|/k̄, ρ the mesh strain-energy ratio;
docs/solvers.md §6.1), i.e. s_i s_j > 1 with the strength s_j = ε ρ_j/(4 ζ_j), ε an upper bound of
every ε_h: min(Σ_h ε_h, 2 max_θ |δk|/k̄) (:func:`fluctuation_bound`; the peak bound is the
tighter one for a stiffness with jumps, whose 1/n tail of lines makes the sum grow with the
number of lines: 0.63 against 0.94 for the default study's analytic spur mesh, 17 modes kept
instead of 24, margins within 1e-3 relative); higher-order tongues need more. Mode j is
kept when s_j s_max ≥ ``strength`` (default 0.1: a factor 10 below the threshold of a combination
with the strongest mode), together with the modes coupled to a kept one by damping or
gyroscopic terms at that speed comparable to their frequency spacing, |C_jk(Ω)| ≥
0.2 |ω_j − ω_k| (the modal amplitude a coupling C_jk mixes into mode j is
≈ |C_jk|/(2|ω_j − ω_k|), here ≥ 10 %); at most 24. At each speed only the candidates below
``band`` × the highest significant stiffness order × fe enter the state (see
:func:`floquet_margin`); speeds with the same modes and steps are computed together.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

try:  # the Padé kernels of scipy.linalg.expm (scipy ≥ 1.9), called per matrix by expm_stack
    from scipy.linalg._matfuncs_expm import pade_UV_calc, pick_pade_structure
except ImportError:  # pragma: no cover - other scipy versions: scipy.linalg.expm itself
    pade_UV_calc = pick_pade_structure = None

from .lattice import as_speed_mesh, common_period
from .model import MeshExcitation, ModalReduction

__all__ = ["FloquetMargin", "floquet_margin", "residual_flexibility", "stability_modes"]

MAGNUS_C = 0.5 + np.array([-1.0, 1.0]) * np.sqrt(3.0) / 6.0


@dataclass(frozen=True, eq=False)
class FloquetMargin:
    """Floquet monodromy results per speed.

    growth_rate : g = ln max|μ| / (2π fe_1 T) (n_speed,) [1] (+inf when the monodromy
        overflows; NaN when the mesh frequencies have no common period, or a mesh is at rest —
        multiplier 0 there: no parametric excitation)
    multiplier : max |μ| over the common period T (n_speed,) [1]: the monodromy's, or
        e^{−ζ_j ω_j T} of a left-out mode when larger
    period : T (n_speed,) [s]; steps : Magnus steps per common period (n_speed,) [1]
    modes : indices of the modes in the monodromy at one speed at least (m,)
    note : per speed, why no monodromy could be formed ("" otherwise)
    error : estimated error of ``growth_rate`` per speed, |g_n − g_{n/2}| at the checked
        speeds of its group (0 where no monodromy was needed) [1]
    converged : per speed, whether that estimate met the tolerance (see
        :func:`floquet_margin`)
    """

    growth_rate: np.ndarray
    multiplier: np.ndarray
    period: np.ndarray
    steps: np.ndarray
    modes: np.ndarray
    note: tuple[str, ...]
    error: np.ndarray
    converged: np.ndarray


def _zeta(basis: ModalReduction) -> np.ndarray:
    if basis.damping_matrix is None:
        return np.asarray(basis.damping_ratios, float)
    return np.diag(basis.damping_matrix) / (2.0 * basis.omega)


def _modal_c(basis: ModalReduction, speeds: Mapping[str, float] | None) -> np.ndarray:
    """C_m(Ω) = Φᵀ C Φ + Σ_s Ω_s Φᵀ G_s Φ (m × m) [1/s]."""
    c = (np.diag(2.0 * basis.damping_ratios * basis.omega) if basis.damping_matrix is None
         else np.array(basis.damping_matrix, float))
    for name, om in (speeds or {}).items():
        if name in basis.gyroscopic and om:
            c = c + float(om) * basis.gyroscopic[name]
    return c


def fluctuation_bound(lines: np.ndarray, samples: int = 16) -> float:
    """An upper bound of every harmonic amplitude |K_h| (h ≥ 1) of the fluctuation δk(θ) =
    Re Σ_{h≥1} K_h e^{i h θ} [N/m]: min(Σ_h |K_h|, 2 max_θ |δk|), the second because
    |K_h| = |(1/π) ∫ δk e^{−i h θ} dθ| ≤ 2 max |δk|. The maximum is taken on ``samples`` points
    per period of the highest line (a stiffness with jumps has a 1/n tail of lines whose sum
    grows like ln H while its peak stays bounded)."""
    k = np.asarray(lines[1:], complex)
    total = float(np.abs(k).sum())
    if k.size == 0 or total == 0.0:
        return total
    theta = np.linspace(0.0, 2.0 * np.pi, samples * k.size, endpoint=False)
    peak = float(np.abs(np.real(np.exp(1j * np.outer(theta, np.arange(1, k.size + 1))) @ k)).max())
    return min(total, 2.0 * peak)


def stability_modes(basis: ModalReduction, meshes: Sequence[MeshExcitation],
                    shaft_speeds: Mapping[str, np.ndarray] | None = None,
                    strength: float = 0.1, max_modes: int = 24) -> np.ndarray:
    """Indices of the modes kept in the monodromy (see the module docstring), sorted.

    strength : keep mode j when s_j s_max ≥ strength [1]; max_modes : cap (the strongest
    first; the two strongest are always kept). ``shaft_speeds`` Ω_s [rad/s] (any shape): the
    largest |Ω_s| sets the gyroscopic coupling of the neighbour rule.
    """
    if basis.n_modes == 0:
        return np.zeros(0, int)
    eps = np.array([fluctuation_bound(me.stiffness_lines) / me.mean_stiffness for me in meshes])
    zeta = np.maximum(_zeta(basis), 1e-6)
    s = (basis.energy_ratio * eps[None]).max(axis=1) / (4.0 * zeta)
    order = np.argsort(-s, kind="stable")
    keep = set(order[:2].tolist())
    keep |= set(np.flatnonzero(s * s.max() >= strength).tolist())
    top = {k: float(np.max(np.abs(v))) for k, v in (shaft_speeds or {}).items()
           if np.size(v)}
    c = np.abs(_modal_c(basis, None))
    for name, om in top.items():
        if name in basis.gyroscopic:
            c = c + om * np.abs(basis.gyroscopic[name])
    om = basis.omega
    for j in list(keep):
        near = c[j] >= 0.2 * np.abs(om - om[j])
        keep |= set(np.flatnonzero(near).tolist())
    kept = [k for k in order if k in keep][:max_modes]
    return np.array(sorted(kept), int)


def residual_flexibility(basis: ModalReduction, system_mesh_vectors, modes: np.ndarray
                         ) -> np.ndarray:
    """r = D (basis residual) + Σ_{left out, above the kept} b_j b_jᵀ/ω_j² (n_mesh²) [m/N]."""
    d = system_mesh_vectors
    r = np.asarray(d @ basis.residual, float)
    r = 0.5 * (r + r.T)
    if modes.size < basis.n_modes:
        above = np.setdiff1d(np.flatnonzero(basis.omega > basis.omega[modes].max(initial=0.0)),
                             modes)
        b = basis.mesh_modal[above]
        r = r + (b / basis.omega[above, None] ** 2).T @ b
    return r


def _fluctuation(lines: Sequence[np.ndarray], fe: np.ndarray, t: np.ndarray) -> np.ndarray:
    """δk_m(t) for speeds fe (S, M) [Hz] at times t (S, K) [s] → (S, K, M) [N/m]."""
    out = np.zeros(t.shape + (len(lines),))
    for m, ln in enumerate(lines):
        if ln.size:
            n = np.arange(1, ln.size + 1)
            ph = np.exp(1j * 2.0 * np.pi * fe[:, m, None, None] * t[..., None] * n)
            out[..., m] = np.real(ph @ ln)
    return out


def _product(p: np.ndarray) -> np.ndarray:
    """P_{n−1} ⋯ P_1 P_0 of p (S, n, d, d) in time order along axis 1 → (S, d, d)."""
    while p.shape[1] > 1:
        if p.shape[1] % 2:
            p = np.concatenate([p[:, 1:-1:2] @ p[:, 0:-1:2], p[:, -1:]], axis=1)
        else:
            p = p[:, 1::2] @ p[:, 0::2]
    return p[:, 0]


def expm_stack(a: np.ndarray) -> np.ndarray:
    """e^A of every matrix of the stack ``a`` (…, d, d): the algorithm of
    :func:`scipy.linalg.expm` (Al-Mohy & Higham, SIAM J. Matrix Anal. Appl. 31 (2009) 970: Padé
    degree and scaling by norm estimates, then squaring), bit for bit, with its Padé kernels
    called directly. scipy's own loop over a stack spends most of its time in per-matrix
    checks (bandwidth, array-namespace dispatch) for the thousands of small exponentials of a
    monodromy; a matrix that is diagonal or triangular (scipy's special cases) goes to
    :func:`scipy.linalg.expm` itself, as does everything when the kernels are unavailable."""
    a = np.asarray(a, float)
    if pick_pade_structure is None or a.shape[-1] < 2 or a.size == 0:
        return sla.expm(a)
    shape, d = a.shape, a.shape[-1]
    flat = a.reshape(-1, d, d)
    lower = np.any(np.tril(flat, -1) != 0, axis=(1, 2))
    upper = np.any(np.triu(flat, 1) != 0, axis=(1, 2))
    out = np.empty_like(flat)
    work = np.empty((5, d, d))
    for i in range(flat.shape[0]):
        if not (lower[i] and upper[i]):
            out[i] = sla.expm(flat[i])
            continue
        work[0] = flat[i]
        degree, squarings = pick_pade_structure(work)
        if degree < 0 or pade_UV_calc(work, degree) != 0:
            out[i] = sla.expm(flat[i])
            continue
        r = work[0]
        for _ in range(squarings):
            r = r @ r
        out[i] = r
    return out.reshape(shape)


def _significant_order(lines: np.ndarray, rel: float = 1e-4) -> int:
    a = np.abs(lines)
    if a.size == 0 or a.max() == 0:
        return 0
    return int(np.flatnonzero(a >= rel * a.max())[-1]) + 1


def _monodromy(basis: ModalReduction, modes: np.ndarray, r: np.ndarray,
               lines: Sequence[np.ndarray], fe: np.ndarray, period: np.ndarray, n: int,
               cs: np.ndarray) -> np.ndarray:
    """Magnus-4 monodromy (s, 2m, 2m), in the scaled state (ω_j η_j, η̇_j), of speeds fe (s, M)
    [Hz], common periods (s,) [s], n steps, modal damping + gyroscopic matrices cs (s, m, m)
    [1/s] of the kept ``modes``."""
    m = modes.size
    nm = fe.shape[1]
    w = basis.omega[modes]
    b = basis.mesh_modal[modes]                                           # (m, M)
    ns = fe.shape[0]
    h = period / n                                                        # (s,)
    t = (np.arange(n)[None, :, None] + MAGNUS_C[None, None]) * h[:, None, None]  # (s, n, 2)
    dk = _fluctuation(lines, fe, t.reshape(ns, -1))                       # (s, 2n, M)
    if nm == 1:
        e = (dk / (1.0 + r[0, 0] * dk))[..., None]                       # (s, 2n, 1, 1)
    else:
        lhs = np.eye(nm) + dk[..., :, None] * r[None, None]
        e = np.linalg.solve(lhs, dk[..., :, None] * np.eye(nm))
    # K(t) W⁻¹ at the Gauss points, W = diag(ω_j): under the similarity S = diag(W, I) (state
    # (ω_j η_j, η̇_j)) A(t) = [[0, W], [−K(t) W⁻¹, −C]] — the same multipliers, ‖h A‖ ~ h ω_top
    # instead of h ω_top² (no squarings in the exponentials, a better-conditioned product)
    # b E bᵀ as one product: Σ_mn E_mn (b_m b_nᵀ) over the M² mesh pairs
    outer = np.einsum("im,jn->mnij", b, b).reshape(nm * nm, m * m)
    kw = ((e.reshape(-1, nm * nm) @ outer).reshape(ns, 2 * n, m, m)
          + np.diag(w**2)) / w                                            # (s, 2n, m, m)
    kw = kw.reshape(ns, n, 2, m, m)
    hh = h[:, None, None, None]
    om = np.zeros((ns, n, 2 * m, 2 * m))
    # Ω = h/2 (A₁ + A₂) + (√3/12) h² [A₂, A₁]; A₁ − A₂ = [[0, 0], [Y, 0]], Y = (K₂ − K₁) W⁻¹,
    # so [A₂, A₁] = [A₀, A₁ − A₂] = [[W Y, 0], [−C Y, −Y W]]
    y = kw[:, :, 1] - kw[:, :, 0]
    c = np.sqrt(3.0) / 12.0 * hh**2
    om[..., :m, :m] = c * (w[:, None] * y)
    om[..., :m, m:] = hh * np.diag(w)
    om[..., m:, :m] = -0.5 * hh * (kw[:, :, 0] + kw[:, :, 1]) - c * (cs[:, None] @ y)
    om[..., m:, m:] = -hh * cs[:, None] - c * (y * w[None, :])
    with np.errstate(over="ignore", invalid="ignore"):
        return _product(expm_stack(om))


def _check_indices(growth: np.ndarray, checks: int) -> np.ndarray:
    """Positions (into ``growth``) of the speeds whose step error is estimated: the ``checks``
    − 2 least stable (largest growth rate: where the stable/unstable decision is made) and the
    first and last speed of the group (the extremes of fe, hence of the steps per mode
    period)."""
    n = growth.size
    if n <= checks:
        return np.arange(n)
    key = np.where(np.isnan(growth), -np.inf, growth)
    worst = np.argsort(-key, kind="stable")[:max(checks - 2, 1)]
    return np.unique(np.concatenate([worst, [0, n - 1]]))


def _agree(fine: np.ndarray, coarse: np.ndarray, rtol: float, atol: float
           ) -> tuple[np.ndarray, np.ndarray]:
    """(error estimate |g_n − g_{n/2}|, accepted) per checked speed; equal values (the
    left-out modes' decay, or both overflowing) are exact."""
    with np.errstate(invalid="ignore"):
        err = np.abs(fine - coarse)
    same = fine == coarse
    err = np.where(same, 0.0, err)
    ok = same | (err <= np.maximum(rtol * np.abs(fine), atol))
    return err, ok


def floquet_margin(basis: ModalReduction, meshes: Sequence[MeshExcitation], system_mesh_vectors,
                   mesh_frequencies: np.ndarray,
                   shaft_speeds: Mapping[str, np.ndarray] | None = None,
                   modes: Sequence[int] | None = None, band: float = 3.0,
                   steps_per_harmonic: float = 0.5, steps_per_cycle: float = 2.0,
                   min_steps: int = 8, residual: bool = True,
                   budget_bytes: float = 1e8, rtol: float = 1e-3, atol: float = 1e-7,
                   checks: int = 4, refinements: int = 4) -> FloquetMargin:
    """Floquet multipliers of the reduced modal system at every speed (module docstring).

    basis : modal reduction of the mean system (damping ratios or projected damping matrix,
        projected gyroscopic matrices, static residual)
    meshes : one :class:`MeshExcitation` per mesh (only the stiffness lines are used)
    system_mesh_vectors : D (n_mesh × n_dof), for the residual flexibility
    mesh_frequencies : fe_m (n_speed, n_mesh) [Hz]
    shaft_speeds : Ω_s [rad/s] per shaft, each (n_speed,): gyroscopic terms at each speed
    modes : candidate modes (default :func:`stability_modes` at each speed's shaft speeds)
    band : at each speed the candidates with f_j ≤ band × H fe_fast are kept in the state
        (H the highest significant stiffness order, |K_n| ≥ 1e-4 of the largest line, in
        orders of the fastest mesh fe_fast); higher ones join the residual flexibility. A mode
        above the band has tongues only of order > 2·band (principal) or > band (combination
        with a low mode), of width ∝ (ε ρ)^order: with band 3 and ε ρ ≤ 0.4 they close for
        ζ ≳ 1e-3. With no mode left the speed is quasi-static: the margin is the slowest decay
        of the mean system, max_j(−ζ_j ω_j)/(2π fe_1) [1] (no steps)
    steps_per_harmonic, steps_per_cycle, min_steps : first Magnus steps per period of the
        fastest mesh ≥ steps_per_harmonic × H, ≥ steps_per_cycle × f_top/fe_fast (f_top the
        highest kept mode) and ≥ min_steps [1], rounded up to even
    rtol, atol, checks, refinements : step-error control. The speeds sharing kept modes and
        steps form a group; at ``checks`` of them (:func:`_check_indices`: the least stable
        and the group's first and last) the monodromy is formed again with half the steps,
        and the group is accepted when |g_n − g_{n/2}| ≤ max(rtol |g_n|, atol) at each
        (a conservative estimate of the error of g_n: fourth order makes it ≈ 15× the
        error); otherwise the group's steps are doubled (the previous run becoming the
        half-step one), at most ``refinements`` times. ``error`` and ``converged`` report it
    residual : include the residual flexibility r (False: plain modal truncation, as
        :func:`pipeline.dynamics.stability.floquet_multipliers`)
    budget_bytes : memory for the batched step exponentials (speeds are chunked) [B]
    """
    fe = as_speed_mesh(mesh_frequencies, len(meshes))
    ns, nm = fe.shape
    given = None if modes is None else np.asarray(modes, int)
    growth = np.full(ns, np.nan)
    mult = np.full(ns, np.nan)
    period = np.full(ns, np.nan)
    steps = np.zeros(ns, int)
    error = np.zeros(ns)
    converged = np.ones(ns, bool)
    note = [""] * ns
    lines = [np.asarray(me.stiffness_lines[1:], complex) for me in meshes]
    ok = np.zeros(ns, bool)
    for i in range(ns):
        if not np.all(fe[i] > 0):                     # at rest: time invariant, stable
            mult[i] = 0.0
            continue
        try:
            period[i] = common_period(fe[i])
            ok[i] = True
        except ValueError as err:
            note[i] = f"no Floquet monodromy: {err}"
    fast = np.where(fe.max(axis=1) > 0, fe.max(axis=1), 1.0)
    h_sig = np.zeros(ns)                              # highest significant order, fastest mesh
    for k, ln in enumerate(lines):
        h_sig = np.maximum(h_sig, _significant_order(ln) * fe[:, k] / fast)
    keys: dict[tuple, list[int]] = {}
    for i in np.flatnonzero(ok):
        cand = given if given is not None else stability_modes(
            basis, meshes, {k: np.asarray(v).ravel()[i] for k, v in (shaft_speeds or {}).items()})
        kept = tuple(cand[basis.frequencies[cand] <= band * h_sig[i] * fast[i]].tolist())
        top = basis.frequencies[list(kept)].max() if kept else 0.0
        per_fast = max(min_steps, int(np.ceil(steps_per_harmonic * h_sig[i])),
                       int(np.ceil(steps_per_cycle * top / fast[i])))
        per_fast += per_fast % 2
        steps[i] = int(np.rint(period[i] * fast[i])) * per_fast
        keys.setdefault((kept, int(steps[i])), []).append(i)
    decay = -_zeta(basis) * basis.omega                                   # mean system [1/s]
    used: set[int] = set()
    for (kept, n), members in keys.items():
        idx = np.asarray(members)
        out = np.setdiff1d(np.arange(basis.n_modes), kept)
        slow = float(decay[out].max(initial=-np.inf))
        floor = np.exp(slow * period[idx])
        if not kept:
            growth[idx] = slow / (2.0 * np.pi * fe[idx, 0])
            mult[idx] = floor
            steps[idx] = 0
            continue
        km = np.asarray(kept)
        used |= set(kept)
        r = (residual_flexibility(basis, system_mesh_vectors, km) if residual
             else np.zeros((nm, nm)))
        cs = np.stack([_modal_c(basis, {k: float(np.asarray(v).ravel()[i])
                                        for k, v in (shaft_speeds or {}).items()}
                                )[np.ix_(km, km)] for i in idx])

        def run(pos: np.ndarray, n_steps: int, km=km, r=r, cs=cs, idx=idx, floor=floor):
            """(max |μ| with the left-out floor, growth rate) at the group's speeds ``pos``."""
            d = 2 * km.size
            per = max(1, int(budget_bytes // (n_steps * d * d * 8 * 6)))
            mu = np.full(pos.size, np.inf)
            for start in range(0, pos.size, per):
                part = pos[start:start + per]
                sel = idx[part]
                psi = _monodromy(basis, km, r, lines, fe[sel], period[sel], n_steps, cs[part])
                fin = np.all(np.isfinite(psi), axis=(1, 2))
                if fin.any():
                    mu[start:start + part.size][fin] = np.abs(
                        np.linalg.eigvals(psi[fin])).max(axis=1)
            mu = np.maximum(floor[pos], mu)
            with np.errstate(divide="ignore"):
                g = np.log(mu) / (2.0 * np.pi * fe[idx[pos], 0] * period[idx[pos]])
            return mu, g

        every = np.arange(idx.size)
        mu, g = run(every, n)
        check = _check_indices(g, checks)
        _, g_half = run(check, n // 2)
        for level in range(refinements + 1):
            err, good = _agree(g[check], g_half, rtol, atol)
            if good.all() or level == refinements:
                break
            g_half = g[check]
            n *= 2
            mu, g = run(every, n)
        mult[idx], growth[idx], steps[idx] = mu, g, n
        error[idx] = float(np.nanmax(err, initial=0.0)) if err.size else 0.0
        converged[idx] = bool(good.all())
    return FloquetMargin(growth, mult, period, steps, np.array(sorted(used), int), tuple(note),
                         error, converged)
