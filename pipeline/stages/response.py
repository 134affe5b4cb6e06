"""Stage ``response``: steady-state dynamic response and bearing loads over a speed block.

For one case, one torque and one speed block, equation (10) of the paper in the form of
docs/equations.md §1,

    M q̈ + C(Ω) q̇ + (K̄ + Σ_m δk_m(t) D_mᵀ D_m) q = F + Σ_m k_m(t) δ_s,m(t) D_mᵀ,

is solved for its periodic steady state at every speed of the block by the solver of
``solver.method`` (:mod:`pipeline.dynamics`):

- ``harmonic_balance`` (default): the harmonic balance reduced to the mesh deflections, on
  the modes of the mean system with a static residual correction (``solver.reduction:
  modal``) or with sparse solves of the full dynamic stiffness (``direct``, for strong
  gyroscopic effects); a lattice p·fe₁ + q·fe₂ for two meshes, coincident lines summed,
  with shaft-order dimensions (sidebands n·fe ± j·f_shaft, |j| ≤ ``solver.shaft_harmonics``)
  when the stiffness stage's lines cover a pinion revolution (:func:`revolution_lines`);
- ``newmark``: the time-domain reference (average acceleration, rank-1 updates; in modal
  coordinates for ``solver.reduction: modal``, on the full sparse system for ``direct``);
- ``spectral_iteration``: the spectral iterative method with a fallback to the direct
  reduced solve where it diverges.

The drive train is read from the model and basis stages' files alone
(:func:`pipeline.stages.basis.damped_drive_train`, with the basis file's group damping, checked
against the stored matrices) and its modes are the basis stage's
(:func:`pipeline.stages.basis.stored_modes`, the same modes as the modes stage's) up to
``modal.max_frequency`` (default: 2 × ``solver.harmonics``
× the highest mesh frequency of the block, the rule of docs/solvers.md §3, with the static
residual correction); the
fluctuations k_m and the loaded STE δ_s,m are
the stiffness stage's Fourier lines stored in the model file, each pinion clocked by
``meshes.<name>.clocking_deg`` (mesh phasing). Damping: the physical damping
matrix of the basis stage (bearings, meshes, and the internal group damping that stands for
``damping.rayleigh_stiffness`` and ``damping.modal_ratio``, :mod:`pipeline.study.damping`), the same
for both reductions (the modal one projects it); nothing acts on an inertial ground, so the
bearing loads balance the inertia of the train. Bearing loads are written as the total load of
docs/equations.md §6, ``bearing_load`` = K_B q + C_B q̇ (the load on the housing), with the
bearings' 6 × 6 stiffness and damping matrices ``bearing_stiffness`` and ``bearing_damping``;
its elastic part K_B q is :func:`elastic_bearing_load` of the file (derived on read, not
stored twice). Gyroscopic terms act at each shaft's own speed. The
static load F (input torque and output reaction) gives the mean (0 Hz) bearing loads.
Parametrically unstable speeds are flagged (``stable`` = 0, amplitudes NaN), never
presented as a steady state.

Command line::

    python -m pipeline.stages.response --slice JSON --model results/.../model/T955.nc
        --basis results/.../basis/T955.nc --output ...nc
"""

from __future__ import annotations

import dataclasses
import logging
import sys
import time

import numpy as np
import xarray as xr

from pipeline import numerics, registry
from pipeline.cli import run_main, run_stage, stage_parser
from pipeline.dynamics.contact import minimum_over_period
from pipeline.dynamics.harmonic_balance import solve_harmonic_balance
from pipeline.dynamics.model import (
    MeshExcitation,
    OutputOperator,
    clocked,
    distribute,
    modal_reduction,
)
from pipeline.dynamics.newmark import solve_newmark
from pipeline.dynamics.spectral import solve_spectral
from pipeline.dynamics.stability import mark_unstable
from pipeline.fem import assembly, static
from pipeline.io import read_model_and_basis
from pipeline.modal.eigen import band_top
from pipeline.stages.basis import damped_drive_train, stored_modes
from pipeline.study.solver import solver_options
from pipeline.study.speeds import speed_block

LOG = logging.getLogger("pipeline.stages.response")

#: speeds solved together between two progress lines of the log (a long block's first chunk
#: builds the lattice-point complex modes of the gyroscopic modal path for the whole block,
#: :class:`pipeline.dynamics.receptances.LatticeModes`)
SPEEDS_PER_CHUNK = 512
#: lines below this fraction of the largest line of a stiffness/STE signal are round-off [1]
LINE_FLOOR = 1e-10


def concatenate_responses(parts: list):
    """One :class:`pipeline.dynamics.result.Response` from responses of consecutive
    speed chunks (same lattice of lines)."""
    if len(parts) == 1:
        return parts[0]
    first = parts[0]
    for part in parts[1:]:
        if not (np.array_equal(part.mesh_orders, first.mesh_orders)
                and np.array_equal(part.shaft_orders, first.shaft_orders)):
            raise RuntimeError("speed chunks gave different line lattices")
    return dataclasses.replace(
        first,
        frequencies=np.concatenate([p.frequencies for p in parts]),
        mesh_frequencies=np.concatenate([p.mesh_frequencies for p in parts]),
        dte=np.concatenate([p.dte for p in parts]),
        mesh_force=np.concatenate([p.mesh_force for p in parts]),
        outputs={k: np.concatenate([p.outputs[k] for p in parts]) for k in first.outputs},
        diagnostics={k: (np.concatenate([np.atleast_1d(p.diagnostics[k]) for p in parts])
                         if np.ndim(v) == 1 else v) for k, v in first.diagnostics.items()},
        stable=np.concatenate([np.asarray(p.stable) for p in parts]),
        stability_reason=tuple(r for p in parts for r in p.stability_reason),
    )


def revolution_lines(orders: np.ndarray, lines: np.ndarray, teeth: int,
                     mesh: str) -> tuple[np.ndarray, int]:
    """Lines of one mesh by shaft order and their span P in mesh periods.

    ``orders`` are the model file's mesh orders. When every nonzero line sits at a whole mesh
    order, P = 1 and line n is mesh order n. Otherwise (an STE over one pinion revolution:
    pitch errors, runout, revolution tables) P = z₁ = ``teeth`` and line i is the pinion shaft
    order i, mesh order i/z₁ (frequency i·f_pinion-shaft); a nonzero line at an order that is
    not a multiple of 1/z₁ is an error naming the mesh.
    """
    lines = np.asarray(lines, complex)
    # the stiffness stage's FFT leaves round-off (~1e-13 of the largest line) at every order
    # of a revolution signal; below LINE_FLOOR they are no excitation, and keeping them would
    # couple every shaft order to every other one in the balance
    nonzero = np.abs(lines) > LINE_FLOOR * np.abs(lines).max(initial=0.0)
    whole = np.isclose(orders, np.round(orders), rtol=0.0, atol=1e-9)
    periods = 1 if np.all(whole | ~nonzero) else int(teeth)
    scaled = np.asarray(orders, float) * periods
    index = np.round(scaled)
    bad = nonzero & ~np.isclose(scaled, index, rtol=0.0, atol=1e-6)
    if np.any(bad):
        raise ValueError(f"mesh {mesh}: line at mesh order {orders[bad][0]:.6g} is neither a "
                         f"whole mesh order nor a multiple of 1/z1 = 1/{teeth} (one pinion "
                         "revolution); check the stiffness stage's angle span")
    idx = index[nonzero].astype(int)
    out = np.zeros(int(idx.max(initial=0)) + 1, dtype=complex)
    out[idx] = lines[nonzero]
    return out, periods


def mesh_lines(model_ds: xr.Dataset, model, matrices, clocking_deg: dict) -> list:
    """:class:`~pipeline.dynamics.model.MeshExcitation` of every mesh row from the model
    file's lines of each mesh (:func:`revolution_lines`; shaft orders of the pinion's shaft),
    clocked by ``clocking_deg`` {mesh: deg} (``meshes.<name>.clocking_deg``,
    :func:`pipeline.dynamics.model.clocked`), with
    the mesh damping c_m; a mesh distributed over the face width (``meshes.<name>.slices``)
    then shares them out to its slice rows (:func:`pipeline.dynamics.model.distribute`)."""

    orders = model_ds["order"].values
    teeth = model_ds["pinion_teeth"].values
    vectors = matrices.mesh_vectors.tocsr()
    owner = (np.arange(vectors.shape[0]) if matrices.row_mesh is None
             else np.asarray(matrices.row_mesh, int))
    first = [int(np.flatnonzero(owner == m)[0]) for m in range(len(model.meshes))]
    meshes, contact = [], {}
    for i, name in enumerate(model_ds["mesh"].values.tolist()):
        k_lines, p_k = revolution_lines(orders, model_ds["mesh_stiffness_harmonic"].values[i],
                                        int(teeth[i]), name)
        s_lines, p_s = revolution_lines(orders, model_ds["ste_harmonic"].values[i],
                                        int(teeth[i]), name)
        periods = max(p_k, p_s)
        if p_k != p_s:   # one signal at whole orders only: re-index it by shaft order
            k_lines, s_lines = (_spread(x, periods) if p == 1 else x
                                for x, p in ((k_lines, p_k), (s_lines, p_s)))
        k_lines[0] = k_lines[0].real
        s_lines[0] = s_lines[0].real
        shaft = model.nodes[model.meshes[i].nodes[0]].shaft
        me = MeshExcitation(vectors[first[i]].toarray().ravel(), k_lines, s_lines,
                            float(model_ds["normal_load"].values[i]), name,
                            mesh_periods=periods, shaft=shaft, damping=model.meshes[i].damping)
        angle = float(clocking_deg.get(name, 0.0))
        meshes.append(clocked(me, np.radians(angle), int(teeth[i])) if angle else me)
        if "mesh_face_resolved" in model_ds and model_ds["mesh_face_resolved"].values[i]:
            contact[i] = _contact_lines(model_ds, np.flatnonzero(owner == i), me,
                                        np.radians(angle), int(teeth[i]))
    return distribute(matrices, meshes, contact)


def _contact_lines(model_ds: xr.Dataset, rows: np.ndarray, me, angle: float, teeth: int):
    """(K, S, W) of the rows of a mesh whose rows come from the tooth contact (model file
    ``mesh_row_*``), indexed and clocked as the mesh's own lines ``me``."""
    orders = model_ds["order"].values
    out = []
    for var in ("mesh_row_stiffness_harmonic", "mesh_row_ste_harmonic"):
        table = []
        for r in rows:
            lines, periods = revolution_lines(orders, model_ds[var].values[r], teeth, me.name)
            if periods != me.mesh_periods:
                lines = _spread(lines, me.mesh_periods) if periods == 1 else lines
            lines[0] = lines[0].real
            table.append(lines)
        size = max(x.size for x in table)
        table = np.array([np.pad(x, (0, size - x.size)) for x in table])
        if angle:
            table = table * np.exp(1j * np.arange(size) * teeth * angle / me.mesh_periods)
        out.append(table)
    return out[0], out[1], model_ds["mesh_row_contact_load"].values[rows]


def _spread(lines: np.ndarray, periods: int) -> np.ndarray:
    """Lines by whole mesh order n placed at shaft order n·P."""
    out = np.zeros((lines.size - 1) * periods + 1, complex)
    out[::periods] = lines
    return out


@dataclasses.dataclass(frozen=True, eq=False)
class ResponseSetup:
    """What the solve of one speed block is made of (:func:`response_setup`).

    model, built : the drive train (``built`` the :class:`~pipeline.stages.model.BuiltModel`)
    matrices : its assembled matrices with the basis file's physical damping
    meshes : the :class:`~pipeline.dynamics.model.MeshExcitation` of every mesh row
    names : mesh names; block : the speed block; speeds : its input speeds (n_speed,) [rpm]
    fe : mesh frequencies (n_speed, n_mesh) [Hz]
    shaft_speeds : Ω_s per shaft (n_speed,) [rad/s] the gyroscopic terms see
    outputs : the output operators (the total bearing load ``bearings``)
    load : the static load F (n_dof,) [N, N·m]
    basis : the modal reduction of the mean system up to the block's limit
    options : the solver options
    """

    model: object
    built: object
    matrices: object
    meshes: list
    names: list
    block: object
    speeds: np.ndarray
    fe: np.ndarray
    shaft_speeds: dict
    outputs: list
    load: np.ndarray
    basis: object
    options: object

    def solve(self, index: np.ndarray):
        """The :data:`SOLVERS` solve of ``options.method`` at the speeds ``index`` of the block
        (no stability check: the stage runs it once over the whole block)."""
        gyro = {k: v[index] for k, v in self.shaft_speeds.items()}
        return SOLVERS[self.options.method](self.matrices, self.meshes, self.fe[index],
                                            self.outputs, self.options, self.basis,
                                            shaft_speeds=gyro, static_load=self.load,
                                            stability="none")


#: the periodic-response solver of each ``solver.method``
SOLVERS = {"harmonic_balance": solve_harmonic_balance, "newmark": solve_newmark,
           "spectral_iteration": solve_spectral}


def response_setup(piece: dict, model_ds: xr.Dataset, basis_ds: xr.Dataset) -> ResponseSetup:
    """The drive train, excitations, outputs, static load and modal basis of the block of a
    ``response`` slice (:func:`pipeline.study.slices.response_slice`), from the model-stage
    and basis-stage results: everything :func:`compute_response` solves with."""
    names = model_ds["mesh"].values.tolist()
    built = damped_drive_train(model_ds, basis_ds)
    model = built.model
    matrices = assembly.assemble(model)  # the basis file's physical damping
    if [m.name for m in model.meshes] != names:
        raise RuntimeError("mesh order of the rebuilt model differs from the model file")
    meshes = mesh_lines(model_ds, model, matrices, piece.get("clocking_deg", {}))
    block = speed_block(piece["block"])
    speeds = np.asarray(block.speeds_rpm)
    ratio = dict(zip(model_ds["shaft"].values.tolist(),
                     model_ds["shaft_speed_ratio"].values.tolist(), strict=True))
    per_rpm = static.mesh_frequency_per_rpm(model, ratio, model_ds["pinion_teeth"].values)
    options = solver_options(piece["solver"])
    fe = speeds[:, None] * per_rpm[None, :]
    # signed spin of every shaft about its axis: the ratios are per unit spin of the input
    # shaft about its axis, which turns in the drive sense (operating.rotation)
    sense = built.drive_sense[model.nodes[built.input_node].shaft]
    omega_in = sense * 2.0 * np.pi * speeds / 60.0
    # the speeds the gyroscopic terms see (zero without solver.gyroscopic), also for the
    # stability check
    shaft_speeds = options.spin({s: ratio[s] * omega_in for s in ratio})
    bk, bc = static.bearing_load_operators(model)
    # the total bearing load only: its elastic part K_B X is derived on read
    # (elastic_bearing_load), from the bearing matrices stored beside it
    outputs = [OutputOperator("bearings", bk, bc if bc.nnz else None, unit="N or N*m")]
    basis_matrix = static.rigid_modes(matrices.stiffness, expected=None, model=model)
    load, _ = static.balanced_torque_load(model, basis_matrix, built.input_node,
                                          built.input_torque(float(model_ds["input_torque"])),
                                          built.output_node)
    max_frequency = band_top(options.harmonics, per_rpm, speeds.max(),
                             piece["modal"].get("max_frequency"))
    # the basis stage's modes of the mean system up to the block's limit (the modes stage
    # keeps the same modes up to the sweep's), with the projected physical damping
    basis = modal_reduction(matrices, max_frequency=max_frequency, damping_ratio=None,
                        eigen=stored_modes(basis_ds, max_frequency))
    return ResponseSetup(model, built, matrices, meshes, names, block, speeds, fe,
                         shaft_speeds, outputs, load, basis, options)


def compute_response(piece: dict, model_ds: xr.Dataset, basis_ds: xr.Dataset) -> xr.Dataset:
    """The ``response`` stage for one config slice (see
    :func:`pipeline.study.slices.response_slice`) and its model-stage and basis-stage results."""

    started = time.perf_counter()
    setup = response_setup(piece, model_ds, basis_ds)
    model, matrices, meshes, names = setup.model, setup.matrices, setup.meshes, setup.names
    block, speeds, fe, basis, options = (setup.block, setup.speeds, setup.fe, setup.basis,
                                         setup.options)
    shaft_speeds = setup.shaft_speeds
    LOG.info("block %s: %d speeds %.6g–%.6g rpm, fe = %s Hz at the top, %d modes up to %.6g Hz,"
             " %s (%s), %d harmonics", block.name, speeds.size, speeds.min(), speeds.max(),
             np.array2string(fe[-1], precision=6), basis.n_modes,
             basis.frequencies.max() if basis.n_modes else 0.0,
             options.method, options.reduction, options.harmonics)

    chunks = [np.arange(i, min(i + SPEEDS_PER_CHUNK, speeds.size))
              for i in range(0, speeds.size, SPEEDS_PER_CHUNK)]
    parts = []
    for chunk in chunks:
        parts.append(setup.solve(chunk))  # stability: once over the block, below
        LOG.info("block %s: %d/%d speeds done (%.1f s)", block.name, chunk[-1] + 1, speeds.size,
                 time.perf_counter() - started)
    # parametric stability of every speed (Floquet monodromy of the reduced modal system, with
    # the margin per speed), for every solver, on the physical damping the solve used
    resp = mark_unstable(concatenate_responses(parts), matrices, meshes, basis,
                         mode="monodromy", on_unstable="nan", shaft_speeds=shaft_speeds)
    unstable = int(np.count_nonzero(~np.asarray(resp.stable)))
    if unstable:
        LOG.warning("block %s: %d of %d speeds are parametrically unstable (flagged; no steady "
                    "state reported there)", block.name, unstable, speeds.size)
    if resp.diagnostics["stability_unconverged"]:
        LOG.warning("block %s: the stability margin's step-error estimate exceeds its tolerance "
                    "at %d of %d speeds (largest estimated error %.3g; attribute "
                    "diagnostic_stability_margin_error)", block.name,
                    resp.diagnostics["stability_unconverged"], speeds.size,
                    resp.diagnostics["stability_margin_error"])
    LOG.info("block %s: %d speeds solved in %.3f s (%d lines)", block.name, speeds.size,
             time.perf_counter() - started, resp.n_line)
    for key, value in resp.diagnostics.items():  # per-speed flags, e.g. spectral fall-backs
        if np.ndim(value) == 1 and np.asarray(value).dtype == bool and np.any(value):
            LOG.info("block %s: %s at %d of %d speeds", block.name, key,
                     int(np.count_nonzero(value)), speeds.size)
    totals = mesh_totals(resp, matrices)
    contact = contact_check(totals, names, block.name)
    guards = response_guards(totals, contact, options, basis_ds, basis, block.name)
    return response_dataset(totals, speeds, model, names, contact, guards)


def response_guards(resp, contact, options, basis_ds: xr.Dataset, basis, block: str) -> dict:
    """The response file's guard attributes (:mod:`pipeline.numerics`), each logged:
    unstable speeds, the stability margin's step-error flags, the Newmark periodicity, the
    harmonic-balance truncation (top harmonic's share of the mesh force), the modal
    truncation (:func:`pipeline.numerics.modal_residual_share` of the bearing loads, f_cut
    the first basis-file mode above the kept ones, else the file's band top) and contact
    loss. Reads the results only."""
    stable = np.asarray(resp.stable, bool)
    context = f"block {block}"
    checks = [
        numerics.check("unstable_speeds", int(np.count_nonzero(~stable)), bool(np.any(~stable)),
                       LOG, context, "amplitudes NaN there (stable = 0, stability_reason)"),
        numerics.check("stability_margin_error", int(resp.diagnostics["stability_unconverged"]),
                       bool(resp.diagnostics["stability_unconverged"]), LOG, context,
                       "diagnostic_stability_margin_error"),
    ]
    change = resp.diagnostics.get("period_change")
    if change is not None:  # Newmark: transients decayed over the recorded periods?
        change = np.asarray(change, float)
        worst = float(np.max(change)) if change.size else 0.0
        undecayed = [r for r in resp.stability_reason if r.startswith("time integration")]
        checks.append(numerics.check("newmark_transient", worst, bool(undecayed), LOG, context,
                                     f"{len(undecayed)} speed(s) not periodic, amplitudes NaN "
                                     "(raise the transient length or steps_per_period)"))
    if options.method != "newmark":  # the lattice truncation |k| ≤ N of the solve
        share = numerics.top_harmonic_share(resp.mesh_force, resp.line_members,
                                            resp.mesh_orders.shape[1], resp.harmonics,
                                            resp.frequencies, stable)
        checks.append(numerics.check("harmonic_truncation", share,
                                     share > numerics.HARMONIC_SHARE_TOL, LOG, context,
                                     "raise solver.harmonics"))
    if options.reduction == "modal" and basis is not None:
        top = float(basis.frequencies.max()) if basis.n_modes else 0.0
        above = basis_ds["natural_frequency"].values
        above = above[above > top * (1.0 + 1e-12)]
        # no mode of the file left out: the first one lies above the file's band top (none
        # at all when the file holds every mode)
        cut = (float(above.min()) if above.size else np.inf if basis_ds.attrs["complete"]
               else max(top, float(basis_ds.attrs["band_top"])))
        share = numerics.modal_residual_share(resp.frequencies, resp.outputs["bearings"], cut,
                                              stable)
        checks.append(numerics.check("modal_residual", share,
                                     share > numerics.MODAL_RESIDUAL_TOL, LOG, context,
                                     f"first mode left out {cut:.6g} Hz; raise "
                                     "modal.max_frequency"))
    lost = int(np.count_nonzero(contact.loss & stable[:, None]))
    checks.append(numerics.check("contact_loss", lost, lost > 0, LOG, context,
                                 "the linear mesh model does not hold there (contact_loss)"))
    return numerics.collect(checks)


def mesh_totals(resp, matrices):
    """Per mesh from per mesh row (slice): the mesh force is the sum of its rows' forces and
    the DTE their stiffness-weighted mean Σ w_r D_r q (the DTE at the mesh point, since
    Σ w_s ξ_s = 0). Unchanged for single-point meshes."""
    owner = matrices.row_mesh
    if owner is None or np.array_equal(owner, np.arange(len(owner))):
        return resp
    k = np.asarray(matrices.mesh_stiffness, float)
    weight = k / assembly.sum_rows_by_mesh(k, owner)[owner]
    return dataclasses.replace(
        resp, mesh_force=assembly.sum_rows_by_mesh(resp.mesh_force, owner, axis=1),
        dte=assembly.sum_rows_by_mesh(resp.dte * weight[None, :, None], owner, axis=1))


def contact_check(resp, names, block: str):
    """Smallest dynamic mesh force over the period at every speed
    (:func:`pipeline.dynamics.contact.minimum_over_period`), contact loss logged per mesh."""
    force = np.nan_to_num(resp.mesh_force)             # unstable speeds carry NaN lines
    check = minimum_over_period(resp.frequencies, resp.mesh_frequencies[:, 0], force)
    stable = np.asarray(resp.stable, bool)
    for m, name in enumerate(names):
        margin = np.where(stable, check.margin[:, m], np.inf)
        lost = np.flatnonzero(stable & check.loss[:, m])
        if lost.size:
            LOG.warning("block %s, mesh %s: contact loss (the dynamic mesh force reaches zero; "
                        "the linear mesh model does not hold there) at %d of %d speeds, first "
                        "at %.6g Hz mesh frequency", block, name, lost.size, margin.size,
                        resp.mesh_frequencies[lost[0], m])
        if np.any(stable):
            LOG.info("block %s, mesh %s: smallest min F(t)/W over the block %.4g", block, name,
                     float(margin.min()))
    return check


def response_dataset(resp, speeds, model, names, contact, guards: dict | None = None
                     ) -> xr.Dataset:
    """The stage result in the layout of docs/conventions.md §5 (``contact``: the
    :class:`pipeline.dynamics.contact.ContactCheck` of the mesh forces; ``guards``: the
    attributes of :func:`response_guards`)."""
    n_speed, n_line = resp.frequencies.shape
    n_bearing = len(model.bearings)
    loads = resp.outputs["bearings"].reshape(n_speed, n_bearing, 6, n_line)
    positions = np.array([model.nodes[b.node].position for b in model.bearings]).reshape(-1, 3)
    shafts = [s.name for s in model.shafts]
    # every shaft of the model; zero for shafts whose orders are no lattice dimension
    shaft_orders = np.zeros((n_line, len(shafts)))
    for c, name in enumerate(resp.shafts):
        shaft_orders[:, shafts.index(name)] = resp.shaft_orders[:, c]
    data = {
        "frequency": (("speed", "line"), resp.frequencies, registry.attrs("frequency")),
        "mesh_order": (("line", "mesh"), resp.mesh_orders.astype(float),
                       registry.attrs("mesh_order")),
        "shaft_order": (("line", "shaft"), shaft_orders, registry.attrs("shaft_order")),
        "mesh_frequency": (("speed", "mesh"), resp.mesh_frequencies,
                           registry.attrs("mesh_frequency")),
        "bearing_load": (("speed", "bearing", "component", "line"), loads,
                         registry.attrs("bearing_load")),
        # K_B and C_B of F_B = K_B u + C_B u̇ (u = T q, static.bearing_load_operators): the
        # elastic part K_B q of bearing_load is derived from them (elastic_bearing_load)
        "bearing_stiffness": (("bearing", "component", "component_2"),
                              np.array([b.stiffness for b in model.bearings], float)
                              .reshape(n_bearing, 6, 6), registry.attrs("bearing_stiffness")),
        "bearing_damping": (("bearing", "component", "component_2"),
                            np.array([b.damping for b in model.bearings], float)
                            .reshape(n_bearing, 6, 6), registry.attrs("bearing_damping")),
        "dynamic_transmission_error": (("speed", "mesh", "line"), resp.dte,
                                       registry.attrs("dynamic_transmission_error")),
        "mesh_force": (("speed", "mesh", "line"), resp.mesh_force, registry.attrs("mesh_force")),
        "bearing_position": (("bearing", "xyz"), positions,
                             registry.attrs("bearing_position")),
        "stable": ("speed", np.asarray(resp.stable, dtype=np.int8),
                   registry.attrs("stable")),
        "stability_reason": ("speed", np.array(resp.stability_reason, dtype=str),
                             registry.attrs("stability_reason")),
        "minimum_mesh_force": (("speed", "mesh"), _valid(contact.minimum, resp.stable),
                               registry.attrs("minimum_mesh_force")),
        "contact_margin": (("speed", "mesh"), _valid(contact.margin, resp.stable),
                           registry.attrs("contact_margin")),
        "contact_loss": (("speed", "mesh"), (contact.loss & np.asarray(resp.stable, bool)[:, None])
                         .astype(np.int8), registry.attrs("contact_loss")),
        "stability_margin": ("speed", np.full(n_speed, np.nan) if resp.stability_margin is None
                             else np.asarray(resp.stability_margin, float),
                             registry.attrs("stability_margin")),
    }
    coords = {
        "speed": ("speed", speeds, registry.attrs("speed")),
        "line": ("line", np.arange(n_line, dtype=np.int32), registry.attrs("line")),
        "mesh": ("mesh", names, registry.attrs("mesh")),
        "shaft": ("shaft", shafts, registry.attrs("shaft")),
        "bearing": ("bearing", [b.name for b in model.bearings], registry.attrs("bearing")),
        "component": ("component", list(registry.COMPONENTS), registry.attrs("component")),
        "xyz": ("xyz", ["X", "Y", "Z"], registry.attrs("xyz")),
    }
    diagnostics = {k: v for k, v in resp.diagnostics.items()
                   if isinstance(v, int | float | str | bool | np.integer | np.floating)}
    attrs = {"solver": resp.method, "harmonics": int(resp.harmonics),
             "shaft_harmonics": int(resp.shaft_harmonics),
             "bearing_load_units": "Fx Fy Fz in N, Mx My Mz in N*m; load of the shaft on the "
             "housing; the 0 Hz line is the mean load",
             "bearing_load_kind": registry.BLOCKED_FORCES,
             "contact_period_exact": int(contact.exact_period),
             **{f"diagnostic_{k}": (v.item() if isinstance(v, np.generic) else v)
                for k, v in diagnostics.items()}, **(guards or {})}
    attrs = {k: (int(v) if isinstance(v, bool) else v) for k, v in attrs.items()}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def elastic_bearing_load(response: xr.Dataset) -> xr.DataArray:
    """Elastic part K_B q of the bearing loads of a response dataset [N or N*m] (speed,
    bearing, component, line), docs/equations.md §6, derived from the stored total load.

    Per bearing, line and speed the total load is F = (K + iωC) u with u = T q the bearing's
    relative displacements (:func:`pipeline.fem.static.bearing_load_operators`), K and C
    (``bearing_stiffness``, ``bearing_damping``) real symmetric positive semi-definite and
    ω = 2π f (``frequency``). Then K u = K (K + iωC)⁺ F exactly: the null space of K + iωC
    (ω real) is that of K and C together (uᴴKu = −iω uᴴCu forces both to 0), so the part of u
    the pseudo-inverse leaves out carries no elastic load. At 0 Hz the two are equal; NaN
    lines (unstable speeds) stay NaN. Round-off only (≈1e-16 of the line, the conditioning of
    K + iωC).
    """
    total = response["bearing_load"].transpose("speed", "bearing", "component", "line")
    k = response["bearing_stiffness"].values
    c = response["bearing_damping"].values
    omega = 2.0 * np.pi * response["frequency"].transpose("speed", "line").values
    values = total.values
    finite = np.isfinite(omega)
    w = np.where(finite, omega, 0.0)
    out = np.empty_like(values)
    for b in range(k.shape[0]):
        if np.count_nonzero(k[b] - np.diag(np.diag(k[b]))) == 0 \
                and np.count_nonzero(c[b] - np.diag(np.diag(c[b]))) == 0:
            # diagonal K and C: component by component, K u = k F / (k + iωc) (0 where both
            # k and c are 0: no load there)
            kd, cd = np.diag(k[b])[None, :, None], np.diag(c[b])[None, :, None]
            dyn = kd + 1j * w[:, None, :] * cd
            safe = np.where(dyn == 0, 1.0, dyn)
            out[:, b] = np.where(dyn == 0, 0.0, kd * values[:, b] / safe)
        else:   # (speed, line, 6, 6) dynamic stiffness of bearing b at every line
            dyn = k[b][None, None] + 1j * w[:, :, None, None] * c[b][None, None]
            u = np.einsum("slij,sjl->sil", np.linalg.pinv(dyn, rcond=1e-13),
                          np.nan_to_num(values[:, b]))
            out[:, b] = np.einsum("ij,sjl->sil", k[b], u)
    out[~np.isfinite(values)] = np.nan
    return xr.DataArray(out, dims=total.dims, coords=total.coords,
                        attrs=registry.attrs("bearing_load_elastic"))


def _valid(values: np.ndarray, stable) -> np.ndarray:
    """Per-speed values with NaN at parametrically unstable speeds."""
    return np.where(np.asarray(stable, bool)[:, None], values, np.nan)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point (see the module docstring)."""
    parser = stage_parser("pipeline.stages.response", __doc__)
    parser.add_argument("--model", required=True, help="result of the model stage")
    parser.add_argument("--basis", required=True, help="result of the basis stage")
    args = parser.parse_args(argv)
    run_stage("response", args,
              lambda piece: compute_response(piece, *read_model_and_basis(args.model, args.basis,
                                                                         "response")), LOG)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, "response"))
