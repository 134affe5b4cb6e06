"""Parametric instability of the linear time-periodic mesh system (docs/solvers.md §6).

* :func:`check_stability` (mode ``"monodromy"``, the default of every solver): Floquet
  monodromy of the reduced modal system at every speed (fourth-order Magnus, static residual,
  gyroscopic terms at that speed; :mod:`pipeline.dynamics.monodromy`), unstable when
  max |μ| > 1 + tol, with the margin max Re(s)/(2π fe_1) per speed. It finds every tongue the
  kept modes produce, of any order (the second Mathieu tongue near fe ≈ f_j from a pure first
  harmonic included), at a cost comparable to the harmonic-balance solve.
* :func:`stability_screen` — first-order screen on the modes of the mean system: with the
  modal stiffness fluctuation δk_h b_j² = ε_h ρ_j ω_j² (ε_h = |K_h|/k̄, ρ_j the mesh
  strain-energy ratio) the principal tongue near h·fe ≈ 2 f_j exists when ε_h ρ_j > 4ζ_j and
  spans h·fe ∈ 2 f_j [1 ∓ √((ε_h ρ_j/4)² − ζ_j²)] (Mathieu first order, docs/validation.md §1). Sum
  combination tongues near h·fe ≈ f_i + f_j use the same formula with ρ → √(ρ_i ρ_j),
  ζ → √(ζ_i ζ_j) and 2 f_j → f_i + f_j (a heuristic generalisation, hence only a screen). The
  band is widened by ``margin``. Only first-order tongues: mode ``"screen"`` misses the
  higher-order ones; it remains as the fallback where the mesh frequencies have no common
  period, and as the names of the tongues.
* :func:`floquet_multipliers` — monodromy matrix of the modal equations over one common period
  (DOP853, rtol 1e-11), the eigenvalues are the Floquet multipliers (mode ``"floquet"`` at every
  speed, ``"screen"`` where the screen flags; the reference of the Magnus monodromy in the
  tests, ~50× slower).
* :func:`unstable_speeds` / :func:`mark_unstable` — flag speeds (boolean array + reason, and
  the margin) so that a result there is never presented as a steady state."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

import numpy as np
import scipy.sparse as sp
from scipy.integrate import solve_ivp

from .lattice import as_speed_mesh, common_period
from .model import MeshExcitation, ModalReduction, modal_reduction, row_dimensions
from .monodromy import floquet_margin

__all__ = ["MODES", "ParametricInstability", "StabilityCheck", "check_stability",
           "common_period", "floquet_multipliers", "mark_unstable", "stability_screen",
           "unstable_speeds"]


class ParametricInstability(RuntimeError):
    """The linear time-periodic system has no stable steady state at some speed points."""


def _damping(basis: ModalReduction, modes: np.ndarray, shaft_speeds: Mapping[str, float] | None):
    if basis.damping_matrix is None:
        c = np.diag(2.0 * basis.damping_ratios * basis.omega)
    else:
        c = basis.damping_matrix.copy()
    for name, om in (shaft_speeds or {}).items():
        if name in basis.gyroscopic:
            c = c + float(om) * basis.gyroscopic[name]
    return c[np.ix_(modes, modes)]


def floquet_multipliers(basis: ModalReduction, meshes: Sequence[MeshExcitation],
                        mesh_frequencies: np.ndarray, modes: Sequence[int] | None = None,
                        shaft_speeds: Mapping[str, float] | None = None,
                        rtol: float = 1e-11) -> np.ndarray:
    """Floquet multipliers μ (2m,) of the modal equations at one speed point.

    η̈ + C_m η̇ + (Λ + Σ_r δk_r(t) b_r b_rᵀ) η = 0 on the modes ``modes`` (default all) of
    ``basis``, r over the mesh rows; δk_r(t) = Re Σ_{n≥1} K_{r,n} e^{i n 2π fe_d(r) t} [N/m];
    ``mesh_frequencies`` fe_d (n_dimension,) [Hz]; ``shaft_speeds`` Ω_s [rad/s]. The residual
    flexibility is not part of the state (modal truncation). Monodromy by DOP853 over the
    common period (rtol ``rtol``).
    """
    fe_dim = np.atleast_1d(np.asarray(mesh_frequencies, float))
    fe = fe_dim[row_dimensions(meshes)]                             # per row
    modes = np.arange(basis.n_modes) if modes is None else np.asarray(modes, int)
    m = modes.size
    lam = basis.omega[modes] ** 2
    c = _damping(basis, modes, shaft_speeds)
    b = basis.mesh_modal[modes]                                     # (m, M)
    outer = np.einsum("im,jm->mij", b, b)                           # (M, m, m)
    # whole mesh orders only: shaft-order (sideband) lines of excitations over P > 1 mesh
    # periods are left out of the monodromy (their common period is up to P mesh periods;
    # the screen below checks their tongues)
    lines = [np.asarray(me.whole_order_lines()[1:], complex) for me in meshes]
    period = common_period(fe_dim)

    def dk(t):
        out = np.zeros(len(meshes))
        for i, ln in enumerate(lines):
            if ln.size:
                n = np.arange(1, ln.size + 1)
                out[i] = np.real(np.sum(ln * np.exp(1j * n * 2.0 * np.pi * fe[i] * t)))
        return out

    def rhs(t, z):
        phi = z.reshape(2 * m, 2 * m)
        kt = np.diag(lam) + np.einsum("m,mij->ij", dk(t), outer)
        top = phi[m:]
        bottom = -kt @ phi[:m] - c @ phi[m:]
        return np.concatenate([top, bottom]).ravel()

    sol = solve_ivp(rhs, (0.0, period), np.eye(2 * m).ravel(), method="DOP853", rtol=rtol,
                    atol=rtol * 1e-3)
    if not sol.success:
        raise RuntimeError(f"Floquet integration failed: {sol.message}")
    mono = sol.y[:, -1].reshape(2 * m, 2 * m)
    return np.linalg.eigvals(mono)


def stability_screen(basis: ModalReduction, meshes: Sequence[MeshExcitation],
                     mesh_frequencies: np.ndarray, margin: float = 2.0,
                     min_width: float = 0.005) -> tuple[np.ndarray, list[list[tuple]]]:
    """First-order parametric-instability screen (see module docstring).

    mesh_frequencies : fe_d (n_speed, n_dimension) [Hz]
    margin : factor on the tongue half-width [1]; min_width : minimum relative half-width of a
        flagged band once the threshold ε_h ρ > 4ζ is met [1]
    Returns (flag (n_speed,) bool, candidates per speed: list of (dimension, h, i, j) tuples).

    The rows of one lattice dimension (the slices of a distributed mesh) act together: the
    modal fluctuation of harmonic h is bounded by Σ_r |K_{r,h}| |b_ri b_rj|, which replaces
    ε_h √(ρ_i ρ_j) ω_i ω_j (equal to it for a single row).
    """
    dims = row_dimensions(meshes)
    fe = as_speed_mesh(mesh_frequencies, int(dims.max()) + 1)
    f = basis.frequencies
    zeta = basis.damping_ratios if basis.damping_matrix is None else (
        np.diag(basis.damping_matrix) / (2.0 * basis.omega))
    flags = np.zeros(fe.shape[0], bool)
    cands: list[list[tuple]] = [[] for _ in range(fe.shape[0])]
    om = basis.omega
    for mi in range(fe.shape[1]):
        rows = np.flatnonzero(dims == mi)
        n_h = max(meshes[r].stiffness_lines.size for r in rows) - 1
        amp = np.zeros((len(rows), n_h))
        for a_, r in enumerate(rows):
            ln = np.abs(meshes[r].stiffness_lines[1:])
            amp[a_, :ln.size] = ln
        b = np.abs(basis.mesh_modal[:, rows])                      # (m, R_d)
        rho = basis.energy_ratio[:, rows].sum(axis=1)
        sig = np.flatnonzero(rho > 1e-6 * max(rho.max(initial=0.0), 1e-300))
        periods = meshes[rows[0]].mesh_periods
        kbar = np.array([meshes[r].mean_stiffness for r in rows])
        # |b_ri b_rj| / (ω_i ω_j) ≤ max_i ρ_ir / k̄_r: skip the lines whose bound on ε_h ρ/4
        # stays below the smallest ζ (every mode pair)
        rho_max = (basis.energy_ratio[np.ix_(sig, rows)].max(axis=0, initial=0.0) / kbar
                   if sig.size else np.zeros(rows.size))
        floor = 4.0 * float(np.min(zeta[sig], initial=np.inf))
        for li in range(1, n_h + 1):
            kh = amp[:, li - 1]
            # mesh order of the line (fractional: a shaft-order line, P > 1)
            h = li // periods if li % periods == 0 else li / periods
            if not np.any(kh) or float(np.sum(kh * rho_max)) <= floor:
                continue
            for a, i in enumerate(sig):
                for j in sig[a:]:
                    if rows.size == 1:   # ε_h √(ρ_i ρ_j), as for the single-point element
                        er = kh[0] / kbar[0] * np.sqrt(rho[i] * rho[j])
                    else:
                        er = float(np.sum(kh * b[i] * b[j])) / (om[i] * om[j])
                    z = np.sqrt(zeta[i] * zeta[j])
                    x = (er / 4.0) ** 2 - z**2
                    if x <= 0:
                        continue
                    half = max(margin * np.sqrt(x), min_width)
                    centre = f[i] + f[j]
                    hit = np.abs(h * fe[:, mi] - centre) <= half * centre
                    for s in np.flatnonzero(hit):
                        flags[s] = True
                        cands[s].append((mi, h, int(i), int(j)))
    return flags, cands


def whole_order_rows(meshes: Sequence[MeshExcitation]) -> list[MeshExcitation]:
    """Each mesh row with its lines at whole mesh orders only (line i of a signal spanning
    P mesh periods sits at mesh order i/P: every P-th line), one mesh frequency per row: the
    excitation the monodromy sees (the shaft-order stiffness lines of pitch errors and runout
    are left out of the stability decision, a small perturbation of the mesh-order ones)."""
    out = []
    for me in meshes:
        p = int(me.mesh_periods)
        out.append(dataclasses.replace(me, stiffness_lines=me.stiffness_lines[::p],
                                       ste_lines=me.ste_lines[::p], mesh_periods=1, shaft=None,
                                       dimension=None) if p > 1 or me.dimension is not None
                   else me)
    return out


@dataclasses.dataclass(frozen=True, eq=False)
class StabilityCheck:
    """Outcome of a stability check over the speeds of one call.

    unstable : (n_speed,) bool; reasons : per speed ("" when stable)
    margin : (n_speed,) largest Floquet growth rate max Re(s)/(2π fe_1) [1] (NaN where no
        monodromy was formed); modes : modes of the monodromy (mode "monodromy")
    margin_error : (n_speed,) estimated error of ``margin`` (mode "monodromy": the Magnus
        step-error estimate of :func:`pipeline.dynamics.monodromy.floquet_margin`; modes
        "screen" and "floquet": DOP853 at rtol 1e-11, taken as 0) [1]
    margin_converged : (n_speed,) bool, whether that estimate met its tolerance
    """

    unstable: np.ndarray
    reasons: tuple[str, ...]
    margin: np.ndarray
    modes: np.ndarray
    margin_error: np.ndarray
    margin_converged: np.ndarray


MODES = ("monodromy", "screen", "floquet")


def check_stability(basis: ModalReduction, meshes: Sequence[MeshExcitation],
                    mesh_frequencies: np.ndarray, mode: str = "monodromy",
                    shaft_speeds: Mapping[str, np.ndarray] | None = None, tol: float = 1e-6,
                    floquet_modes: int = 12, mesh_vectors=None) -> StabilityCheck:
    """Flag parametrically unstable speeds and give the margin per speed.

    mode : "monodromy" (default: Magnus monodromy of the reduced modal system at every speed,
        :func:`pipeline.dynamics.monodromy.floquet_margin`, with the static residual and the
        gyroscopic terms at each speed; speeds whose mesh frequencies have no common period
        fall back to the screen), "screen" (the first-order screen, DOP853 Floquet only where
        it flags a tongue; misses higher-order tongues) or "floquet" (DOP853 at every speed)
    tol : a speed is unstable when max |μ| > 1 + tol [1]
    floquet_modes : modes of the DOP853 monodromy ("screen", "floquet"): the screen's
        candidates plus the highest-ρ modes up to this count
    mesh_vectors : D (n_mesh × n_dof) for the residual flexibility (mode "monodromy"; default:
        the meshes' vectors)
    """
    if mode not in MODES:
        raise ValueError(f"stability mode must be one of {MODES}, got {mode!r}")
    dims = row_dimensions(meshes)
    fe = as_speed_mesh(mesh_frequencies, int(dims.max()) + 1)
    ns = fe.shape[0]
    unstable = np.zeros(ns, bool)
    reasons = [""] * ns
    margin = np.full(ns, np.nan)
    kept = np.zeros(0, int)
    if mode == "monodromy":
        d = (np.array([me.vector for me in meshes]) if mesh_vectors is None
             else mesh_vectors)
        fm = floquet_margin(basis, whole_order_rows(meshes), d, fe[:, dims], shaft_speeds)
        kept = fm.modes
        margin = fm.growth_rate
        lost = np.flatnonzero([bool(x) for x in fm.note])
        flags, cands = np.zeros(ns, bool), [[] for _ in range(ns)]
        if lost.size:                         # no common period: the screen decides there
            flags[lost], sub = stability_screen(basis, meshes, fe[lost])
            for i, c in zip(lost, sub, strict=True):
                cands[i] = c
        for s in range(ns):
            if fm.note[s]:
                if flags[s]:
                    unstable[s] = True
                    reasons[s] = (f"screen flags tongue(s) (mesh, h, i, j) {cands[s]} and "
                                  f"{fm.note[s]}")
            elif not fm.multiplier[s] <= 1.0 + tol:
                unstable[s] = True
                reasons[s] = (f"parametric instability: max |Floquet multiplier| = "
                              f"{fm.multiplier[s]:.6g} over the common period, growth rate "
                              f"Re(s)/(2π fe_1) = {fm.growth_rate[s]:.4g} (Magnus monodromy of "
                              f"{kept.size} modes)")
        return StabilityCheck(unstable, tuple(reasons), margin, kept, fm.error, fm.converged)
    flags, cands = stability_screen(basis, meshes, fe)
    check = np.ones(ns, bool) if mode == "floquet" else flags
    rank = np.argsort(-basis.energy_ratio.max(axis=1)) if basis.n_modes else np.zeros(0, int)
    for s in np.flatnonzero(check):
        picked = sorted({k for c in cands[s] for k in c[2:]})
        for k in rank:
            if len(picked) >= min(floquet_modes, basis.n_modes):
                break
            if k not in picked:
                picked.append(int(k))
        sp_s = {k: float(np.asarray(v).ravel()[s]) for k, v in (shaft_speeds or {}).items()}
        try:
            mu = floquet_multipliers(basis, meshes, fe[s], sorted(picked), sp_s)
        except ValueError as err:
            unstable[s] = True
            reasons[s] = f"screen flags tongue(s) {cands[s]} and Floquet is not possible: {err}"
            continue
        mx = float(np.abs(mu).max())
        margin[s] = np.log(mx) / (2.0 * np.pi * fe[s, 0] * common_period(fe[s]))
        if mx > 1.0 + tol:
            unstable[s] = True
            reasons[s] = (f"parametric instability: max |Floquet multiplier| = {mx:.6f}"
                          + (f" (screen tongue(s) (mesh, h, i, j) {cands[s]})" if cands[s]
                             else ""))
    return StabilityCheck(unstable, tuple(reasons), margin, kept, np.zeros(ns),
                          np.ones(ns, bool))


def unstable_speeds(basis: ModalReduction, meshes: Sequence[MeshExcitation],
                    mesh_frequencies: np.ndarray, mode: str = "monodromy",
                    shaft_speeds: Mapping[str, np.ndarray] | None = None, tol: float = 1e-6,
                    floquet_modes: int = 12) -> tuple[np.ndarray, list[str]]:
    """Flag parametrically unstable speeds: (unstable (n_speed,) bool, reason per speed); see
    :func:`check_stability`. The reason names the multiplier (and the screen's tongue: mesh,
    harmonic h, modes i, j), or says the speed could not be confirmed (kept flagged)."""
    chk = check_stability(basis, meshes, mesh_frequencies, mode, shaft_speeds, tol,
                          floquet_modes)
    return chk.unstable, list(chk.reasons)


def mark_unstable(resp, system, meshes: Sequence[MeshExcitation], basis: ModalReduction | None,
                  mode: str = "monodromy", on_unstable: str = "nan",
                  shaft_speeds: Mapping[str, np.ndarray] | None = None):
    """Return ``resp`` with ``stable``/``stability_reason``/``stability_margin`` filled in
    (:func:`check_stability`; speeds the solver already flagged, e.g. a Newmark integration
    that did not become periodic, stay flagged with both reasons); on_unstable = "nan"
    (amplitudes at unstable speeds replaced by NaN), "raise" (ParametricInstability) or
    "keep"."""
    if on_unstable not in ("nan", "keep", "raise"):
        raise ValueError(f"on_unstable must be 'nan', 'raise' or 'keep', got {on_unstable!r}")
    if basis is None:
        basis = modal_reduction(system)
    chk = check_stability(basis, meshes, resp.mesh_frequencies, mode, shaft_speeds,
                          mesh_vectors=sp.csr_matrix(system.mesh_vectors))
    before = ~np.asarray(resp.stable, bool)
    unstable = chk.unstable | before
    reasons = tuple("; ".join(x for x in (old if bad else "", new) if x)
                    for old, new, bad in zip(resp.stability_reason, chk.reasons, before,
                                             strict=True))
    if on_unstable == "raise" and unstable.any():
        bad = np.flatnonzero(unstable)
        raise ParametricInstability(f"unstable at speed index(es) {bad.tolist()}: "
                                    f"{reasons[bad[0]]}")
    dte, mf = resp.dte, resp.mesh_force
    outs = dict(resp.outputs)
    if on_unstable == "nan" and unstable.any():
        dte, mf = dte.copy(), mf.copy()
        dte[unstable] = np.nan
        mf[unstable] = np.nan
        for k, v in outs.items():
            v = v.copy()
            v[unstable] = np.nan
            outs[k] = v
    # the step-error control of the monodromy, per block: the largest estimated error of the
    # margin and the number of speeds whose estimate missed its tolerance (never silent)
    diagnostics = dict(resp.diagnostics,
                       stability_margin_error=float(np.nanmax(chk.margin_error, initial=0.0)),
                       stability_unconverged=int(np.count_nonzero(~chk.margin_converged)))
    return dataclasses.replace(resp, dte=dte, mesh_force=mf, outputs=outs, stable=~unstable,
                               stability_reason=reasons, stability_margin=chk.margin,
                               diagnostics=diagnostics)
