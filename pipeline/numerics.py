"""Numerical guards: one table of what the stages check, the thresholds and what they do.

Each guard measures one way a solution can be numerically wrong although the solver returned
(docs/solvers.md §7). A guard that trips is written to the log (a warning naming the measure
and the threshold) and to the output file's attributes: ``guard_<name>`` holds the measure
(float; the worst over the file) and ``guards_tripped`` the comma-separated names of the
guards that tripped in that file ("" when all are clear); the report's "Numerical
diagnostics" section reads them back (:func:`tripped`). Guards whose action is ``"error"``
stop the stage with the named exception and a message instead (there is no result to flag).

Thresholds are module constants (none is a solver option of config/schema.yaml), each with
its reason below. The measures themselves are pure functions of a stage's results
(:func:`top_harmonic_share`, :func:`modal_residual_share`, :func:`lost_track_points`), so
they add attributes without changing a result number.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

#: κ₁ of the static system (bordered K̄, :func:`pipeline.fem.static.static_condition`)
#: above which the static solution may have lost more than 4 of its 16 digits (κ ε ≈ 1e-4):
#: a near-zero bearing stiffness or a nearly free mechanism [1]
STATIC_CONDITION_LIMIT = 1e12
#: share of the top harmonic N of the harmonic-balance lattice in a mesh's dynamic force
#: |F_N| / max_l |F_l| (fluctuating lines) above which the truncation |k| ≤ N is not
#: converged: the next harmonic, decaying at most geometrically, would change the lines by
#: about as much [1]
HARMONIC_SHARE_TOL = 1e-2
#: (f/f_cut)² |X_l|/max|X| of :func:`modal_residual_share`: the static residual
#: correction's estimated error at a line relative to the block's largest line, above which
#: the modes left out (above f_cut) matter (docs/solvers.md §3); 1 % of the largest line [1]
MODAL_RESIDUAL_TOL = 1e-2
#: MAC below which a Campbell track is taken as lost between two speeds [1]
TRACKING_MAC_MIN = 0.5
#: Newmark: the periodicity tolerance of :func:`pipeline.dynamics.newmark.periodicity`
#: (period-to-period change / DTE fluctuation) above which transients have not decayed [1]
NEWMARK_PERIOD_TOL = 0.05


@dataclass(frozen=True)
class Guard:
    """One numerical guard: ``name`` (the attribute is ``guard_<name>``), the ``stage`` whose
    file carries it, what it ``measure``s, its ``threshold``, its ``action`` ("warn": logged
    and flagged, the result kept; "nan": the affected speeds flagged and their amplitudes
    NaN; "error": the stage stops with ``error``) and where it is detected (``where``)."""

    name: str
    stage: str
    measure: str
    threshold: str
    action: str
    where: str
    error: str = ""

    @property
    def attribute(self) -> str:
        """The file attribute of the measure ("" for an error guard: no file is written)."""
        return "" if self.action == "error" else f"guard_{self.name}"


GUARDS: tuple[Guard, ...] = (
    Guard("free_mechanism", "model", "zero-energy modes of K̄ beyond those the supports allow",
          "null space, tol 1e-12", "error", "study validation; fem/static.py rigid_modes",
          "ConfigError (validation), SingularSupportError"),
    Guard("static_condition", "model", "κ₁ of the bordered static matrix [K̄ N; Nᵀ 0]",
          f"{STATIC_CONDITION_LIMIT:g}", "warn", "fem/static.py static_condition"),
    Guard("eigen_convergence", "basis", "ARPACK convergence; eigenpair residual "
          "‖K̄φ − ω²Mφ‖/‖K̄φ‖; rigid-subspace consistency", "1e-6 (max_residual)", "error",
          "modal/eigen.py mean_modes", "ModalError"),
    Guard("campbell_tracking", "modes", "Campbell points lost (no mode, or MAC with the "
          "previous speed below the limit)", f"MAC {TRACKING_MAC_MIN:g}; 0 points", "warn",
          "numerics.lost_track_points"),
    Guard("campbell_selection", "modes", "no mode to track as configured (sweep below the "
          "modes): the fall-back tracks, or none (attribute campbell_note)", "—", "warn",
          "modal/analysis.py, modal/campbell.py"),
    Guard("singular_dynamic", "response", "singular or non-finite reduced harmonic-balance "
          "or dynamic-stiffness solve", "LU failure", "error",
          "dynamics/harmonic_balance.py, dynamics/receptances.py", "SolverTrouble"),
    Guard("unstable_speeds", "response", "speeds with a Floquet multiplier of modulus "
          "≥ 1 (or a Newmark run that grows)", "0 speeds", "nan",
          "dynamics/stability.py mark_unstable"),
    Guard("stability_margin_error", "response", "speeds whose Floquet margin step-error "
          "estimate exceeds its tolerance", "0 speeds", "warn", "dynamics/monodromy.py"),
    Guard("newmark_transient", "response", "largest period-to-period change of the DTE over "
          "its fluctuation (Newmark)", f"{NEWMARK_PERIOD_TOL:g}", "nan",
          "dynamics/newmark.py periodicity"),
    Guard("harmonic_truncation", "response", "top lattice harmonic's share F_N / F_max of "
          "the dynamic mesh force magnitudes (harmonic balance, spectral iteration)",
          f"{HARMONIC_SHARE_TOL:g}", "warn", "numerics.top_harmonic_share"),
    Guard("modal_residual", "response", "max (f/f_cut)² X/X_max: static residual "
          "correction's error at a line over the largest line (modal reduction)",
          f"{MODAL_RESIDUAL_TOL:g}", "warn",
          "numerics.modal_residual_share"),
    Guard("contact_loss", "response", "(speed, mesh) points whose mesh force reaches zero "
          "within the period", "0 points", "warn", "dynamics/contact.py"),
)

GUARD_BY_NAME: dict[str, Guard] = {g.name: g for g in GUARDS}


def guard_table() -> list[dict]:
    """The guards as rows (guard, stage, measure, threshold, action, attribute) for the
    report and docs/solvers.md §7."""
    return [{"guard": g.name, "stage": g.stage, "measure": g.measure,
             "threshold": g.threshold, "action": g.action if not g.error
             else f"error: {g.error}", "attribute": g.attribute} for g in GUARDS]


def check(name: str, value: float, tripped: bool, log, context: str, detail: str = ""
          ) -> dict:
    """Log guard ``name``'s measure ``value`` (a warning when ``tripped``, else a debug line)
    for ``context`` (e.g. "block nominal") and return its attributes
    {``guard_<name>``: value} with ``name`` in the returned "tripped" list."""
    guard = GUARD_BY_NAME[name]
    if tripped:
        log.warning("%s: numerical guard %s tripped: %s = %.4g (threshold %s; action %s)%s",
                    context, name, guard.measure, value, guard.threshold, guard.action,
                    f": {detail}" if detail else "")
    else:
        log.debug("%s: numerical guard %s clear (%.4g)", context, name, value)
    return {"attrs": {guard.attribute: float(value)}, "tripped": [name] if tripped else []}


def collect(checks: Sequence[dict]) -> dict:
    """File attributes of several :func:`check` results: every ``guard_<name>`` and
    ``guards_tripped`` (comma-separated, "" when all clear)."""
    attrs: dict = {}
    names: list[str] = []
    for c in checks:
        attrs.update(c["attrs"])
        names += c["tripped"]
    attrs["guards_tripped"] = ",".join(names)
    return attrs


def tripped(attrs: Mapping) -> list[tuple[str, float, Guard]]:
    """(name, measure, guard) of every guard a file's ``attrs`` mark as tripped (empty for a
    file written before the guards, or with all clear)."""
    names = [n for n in str(attrs.get("guards_tripped", "")).split(",") if n]
    return [(n, float(attrs.get(f"guard_{n}", np.nan)), GUARD_BY_NAME[n])
            for n in names if n in GUARD_BY_NAME]


def top_harmonic_share(mesh_force: np.ndarray, line_members: Sequence[np.ndarray],
                       n_mesh_dims: int, harmonics: int, frequencies: np.ndarray,
                       stable: np.ndarray | None = None) -> float:
    """Largest share of the top lattice harmonic in the dynamic mesh force [1].

    mesh_force : (n_speed, n_mesh, n_line) complex lines [N]; line_members : per line, the
    lattice points summed into it (k_i, n_mesh_dims + n_shaft), mesh orders first;
    harmonics : the truncation N (|k|_∞ ≤ N over the mesh orders); frequencies : (n_speed,
    n_line) [Hz]; stable : (n_speed,) speeds to include (default all).

    A line is on the outer shell of the lattice when every point summed into it has
    max_m |k_m| = N (a coincident line with a lower-order member is not). share = max over
    speeds and meshes of max_shell |F_l| / max_{f_l > 0} |F_l|: 0 when there is no shell
    line, no fluctuating line or N = 0."""
    shell = np.array([bool(len(m)) and np.abs(np.asarray(m)[:, :n_mesh_dims]).max(axis=1).min()
                      >= harmonics for m in line_members], bool)
    if harmonics <= 0 or n_mesh_dims == 0 or not shell.any():
        return 0.0
    force = np.abs(np.asarray(mesh_force))
    f = np.asarray(frequencies, float)
    if stable is not None:
        keep = np.asarray(stable, bool)
        force, f = force[keep], f[keep]
    if force.size == 0:
        return 0.0
    fluct = np.where((f > 0)[:, None, :], force, 0.0)
    scale = fluct.max(axis=-1)
    top = fluct[..., shell].max(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        share = np.where(scale > 0, top / np.where(scale > 0, scale, 1.0), 0.0)
    share = share[np.isfinite(share)]
    return float(share.max()) if share.size else 0.0


def modal_residual_share(frequencies: np.ndarray, loads: np.ndarray, cut_hz: float,
                         stable: np.ndarray | None = None) -> float:
    """Upper estimate of the static residual correction's error [1], relative to the
    largest line: max_l (f_l / f_cut)² |X_l| / max_l' |X_l'| over the fluctuating lines
    (f_l > 0) of every speed (docs/solvers.md §3: the modes above f_cut respond
    quasi-statically, with a relative error of about (f/f_cut)² at a line of frequency f; it
    applies to the residual part of the line, a share ≤ 1 of it, hence an upper bound).

    frequencies : (n_speed, n_line) line frequencies [Hz]; loads : (n_speed, ..., n_line)
    line amplitudes of an output (bearing loads; the largest over the middle axes counts);
    cut_hz : frequency of the first mode left out of the basis (or a lower bound of it)
    [Hz]; stable : speeds to include. 0 without a fluctuating line or with f_cut = inf."""
    f = np.asarray(frequencies, float)
    amp = np.abs(np.asarray(loads))
    amp = amp.reshape(amp.shape[0], -1, amp.shape[-1]).max(axis=1)
    if stable is not None:
        keep = np.asarray(stable, bool)
        f, amp = f[keep], amp[keep]
    if f.size == 0 or not np.isfinite(cut_hz) or cut_hz <= 0:
        return 0.0
    amp = np.where(np.isfinite(amp) & (f > 0), amp, 0.0)
    scale = amp.max(axis=1, keepdims=True)
    rel = np.divide(amp, scale, out=np.zeros_like(amp), where=scale > 0)
    return float(np.max((f / cut_hz) ** 2 * rel, initial=0.0))


def lost_track_points(frequencies: np.ndarray, mac: np.ndarray) -> int:
    """Campbell (speed, track) points with no mode (NaN frequency) or a MAC with the
    previous speed below :data:`TRACKING_MAC_MIN` [1]."""
    f = np.asarray(frequencies, float)
    m = np.asarray(mac, float)
    return int(np.count_nonzero(~np.isfinite(f) | ~(np.nan_to_num(m, nan=0.0)
                                                   >= TRACKING_MAC_MIN)))
