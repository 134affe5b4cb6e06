"""Stage ``response``: steady-state dynamic response and bearing loads over a speed block.

For one case, one torque and one speed block, equation (10) of the paper in the form of
design.md §5.2,

    M q̈ + C(Ω) q̇ + (K̄ + Σ_m δk_m(t) D_mᵀ D_m) q = F + Σ_m k_m(t) δ_s,m(t) D_mᵀ,

is solved for its periodic steady state at every speed of the block by the solver of
``solver.method`` (:mod:`pipeline.dynamics`):

- ``harmonic_balance`` (default): the harmonic balance reduced to the mesh deflections, on
  the modes of the mean system with a static residual correction (``solver.reduction:
  modal``) or with sparse solves of the full dynamic stiffness (``direct``, for strong
  gyroscopic effects); a lattice p·fe₁ + q·fe₂ for two meshes, coincident lines summed;
- ``newmark``: the time-domain reference (average acceleration, rank-1 updates);
- ``spectral_iteration``: the spectral iterative method with a fallback to the direct
  reduced solve where it diverges.

The drive train is rebuilt from the configuration with the model stage's mean stiffnesses
(:func:`pipeline.model.build_drive_train`) and its modes are computed here up to
``modal.max_frequency`` (default: 2 × ``solver.harmonics`` × the highest mesh frequency of
the block, the rule of the research notes §2.3, with the static residual correction); the
fluctuations k_m and the loaded STE δ_s,m are
the stiffness stage's Fourier lines stored in the model file. Damping: the modal ratio
``damping.modal_ratio`` on the modes of the mean system added to the projected physical
damping (Rayleigh, bearings, meshes). Gyroscopic terms act at each shaft's own speed. The
static load F (input torque and output reaction) gives the mean (0 Hz) bearing loads.
Parametrically unstable speeds are flagged (``stable`` = 0, amplitudes NaN), never
presented as a steady state.

Command line::

    python -m pipeline.response --slice JSON --model results/.../model/T955.nc --output ...nc
"""

from __future__ import annotations

import dataclasses
import logging
import sys
import time

import numpy as np
import xarray as xr

from pipeline import registry
from pipeline.cli import run_stage, stage_parser
from pipeline.config import speed_block
from pipeline.fem import assembly, static
from pipeline.io import read_dataset
from pipeline.model import COMPONENTS, build_drive_train

LOG = logging.getLogger("pipeline.response")

#: speeds solved together between two progress lines of the log
SPEEDS_PER_CHUNK = 16


def concatenate_responses(parts: list):
    """One :class:`pipeline.dynamics.harmonic_balance.Response` from responses of consecutive
    speed chunks (same lattice of lines)."""
    if len(parts) == 1:
        return parts[0]
    first = parts[0]
    for part in parts[1:]:
        if not np.array_equal(part.mesh_orders, first.mesh_orders):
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


def integer_order_lines(orders: np.ndarray, lines: np.ndarray, mesh: str) -> np.ndarray:
    """Lines at whole mesh orders 0, 1, 2, … of one mesh (fractional shaft-order lines, from
    pitch errors or runout, are left out with a warning: the lattice holds mesh orders)."""
    whole = np.isclose(orders, np.round(orders), atol=1e-9)
    fractional = np.abs(lines[~whole])
    if fractional.size and fractional.max() > 1e-6 * max(np.abs(lines).max(), 1e-300):
        LOG.warning("mesh %s: lines at fractional mesh orders (shaft orders, up to %.3g of the "
                    "largest line) are not included in the response", mesh,
                    fractional.max() / np.abs(lines).max())
    picked = np.round(orders[whole]).astype(int)
    out = np.zeros(picked.max() + 1, dtype=complex)
    out[picked] = lines[whole]
    return out


def _basis(matrices, modal_ratio: float, max_frequency: float | None):
    """Modal basis of the mean system, projected physical damping plus the modal ratio."""
    from pipeline.dynamics.model import modal_basis

    basis = modal_basis(matrices, max_frequency=max_frequency, damping_ratio=None)
    if modal_ratio <= 0:
        return basis
    omega = basis.omega
    if basis.damping_matrix is None:
        return dataclasses.replace(basis, damping_ratios=basis.damping_ratios + modal_ratio)
    return dataclasses.replace(basis, damping_matrix=basis.damping_matrix
                               + np.diag(2.0 * modal_ratio * omega))


def compute_response(piece: dict, model_ds: xr.Dataset) -> xr.Dataset:
    """The ``response`` stage for one config slice (see :func:`pipeline.config.response_slice`)
    and its model-stage result."""
    from pipeline.dynamics.harmonic_balance import solve_harmonic_balance
    from pipeline.dynamics.model import MeshExcitation, OutputOperator
    from pipeline.dynamics.newmark import solve_newmark
    from pipeline.dynamics.spectral import solve_spectral
    from pipeline.dynamics.stability import mark_unstable

    started = time.perf_counter()
    names = model_ds["mesh"].values.tolist()
    mean = dict(zip(names, model_ds["mean_mesh_stiffness"].values.tolist(), strict=True))
    built = build_drive_train(piece["case_config"], mean, piece.get("case"))
    model = built.model
    damping = piece["case_config"].get("damping", {})
    matrices = assembly.assemble(model, damping.get("rayleigh_mass", 0.0),
                                 damping.get("rayleigh_stiffness", 0.0))
    if [m.name for m in model.meshes] != names:
        raise RuntimeError("mesh order of the rebuilt model differs from the model file")
    orders = model_ds["order"].values
    meshes = []
    for i, name in enumerate(names):
        k_lines = integer_order_lines(orders, model_ds["mesh_stiffness_harmonic"].values[i], name)
        s_lines = integer_order_lines(orders, model_ds["ste_harmonic"].values[i], name)
        k_lines[0] = k_lines[0].real
        s_lines[0] = s_lines[0].real
        meshes.append(MeshExcitation(matrices.mesh_vectors[i].toarray().ravel(), k_lines,
                                     s_lines, float(model_ds["normal_load"].values[i]), name))
    block = speed_block(piece["block"])
    speeds = np.asarray(block.speeds_rpm)
    ratio = dict(zip(model_ds["shaft"].values.tolist(),
                     model_ds["shaft_speed_ratio"].values.tolist(), strict=True))
    teeth = model_ds["pinion_teeth"].values
    fe = np.stack([teeth[i] * abs(ratio[model.nodes[m.nodes[0]].shaft]) * speeds / 60.0
                   for i, m in enumerate(model.meshes)], axis=1)
    omega_in = 2.0 * np.pi * speeds / 60.0
    with_gyro = piece["solver"].get("gyroscopic", True)
    shaft_speeds = {s: ratio[s] * omega_in * (1.0 if with_gyro else 0.0) for s in ratio}
    bk, bc = static.bearing_load_operators(model)
    outputs = [OutputOperator("bearings", bk, bc if bc.nnz else None, unit="N or N*m")]
    basis_matrix = static.rigid_modes(matrices.stiffness, expected=None, model=model)
    sense = built.drive_sense[model.nodes[built.input_node].shaft]
    load, _ = static.balanced_torque_load(model, basis_matrix, built.input_node,
                                          sense * piece["input_torque"], built.output_node)
    solver = piece["solver"]
    harmonics = solver["harmonics"]
    max_frequency = piece["modal"].get("max_frequency")
    if max_frequency is None:
        max_frequency = 2.0 * harmonics * fe.max()  # notes §2.3: 1.5–2 × the top line
    method = solver["method"]
    reduction = solver.get("reduction", "modal")
    basis = _basis(matrices, damping.get("modal_ratio", 0.0), max_frequency)
    if reduction == "direct" and damping.get("modal_ratio", 0.0) > 0:
        LOG.warning("solver.reduction direct: the dynamic stiffness uses the physical damping "
                    "(Rayleigh, bearings, meshes) only; damping.modal_ratio = %g is not applied",
                    damping["modal_ratio"])
    LOG.info("block %s: %d speeds %.6g–%.6g rpm, fe = %s Hz at the top, %d modes up to %.6g Hz,"
             " %s (%s), %d harmonics", block.name, speeds.size, speeds.min(), speeds.max(),
             np.array2string(fe[-1], precision=6), basis.n_modes,
             basis.frequencies.max() if basis.n_modes else 0.0,
             method, reduction, harmonics)
    def solve(chunk):
        fe_c = fe[chunk]
        gyro = {k: v[chunk] for k, v in shaft_speeds.items()}
        # the stability check runs once over the whole block, below
        if method == "harmonic_balance":
            return solve_harmonic_balance(matrices, meshes, fe_c, outputs, harmonics, basis,
                                          reduction, gyro, load, stability="none")
        if method == "spectral_iteration":
            return solve_spectral(matrices, meshes, fe_c, outputs, harmonics, basis, reduction,
                                  gyro, load, tol=solver.get("tolerance", 1e-10),
                                  stability="none")
        return solve_newmark(matrices, meshes, fe_c, outputs, harmonics, basis,
                             steps_per_period=solver.get("steps_per_period", 200),
                             richardson=solver.get("richardson", False), stability="none",
                             static_load=load, shaft_speeds=gyro)

    chunks = [np.arange(i, min(i + SPEEDS_PER_CHUNK, speeds.size))
              for i in range(0, speeds.size, SPEEDS_PER_CHUNK)]
    parts = []
    for chunk in chunks:
        parts.append(solve(chunk))
        LOG.info("block %s: %d/%d speeds done (%.1f s)", block.name, chunk[-1] + 1, speeds.size,
                 time.perf_counter() - started)
    # parametric stability of every speed (Floquet monodromy of the reduced modal system, with
    # the margin per speed), for every solver; with reduction direct, on the physical damping
    stability_basis = basis if reduction != "direct" else _basis(matrices, 0.0, max_frequency)
    resp = mark_unstable(concatenate_responses(parts), matrices, meshes, stability_basis,
                         mode="monodromy", on_unstable="nan", shaft_speeds=shaft_speeds)
    unstable = int(np.count_nonzero(~np.asarray(resp.stable)))
    if unstable:
        LOG.warning("block %s: %d of %d speeds are parametrically unstable (flagged; no steady "
                    "state reported there)", block.name, unstable, speeds.size)
    LOG.info("block %s: %d speeds solved in %.3f s (%d lines)", block.name, speeds.size,
             time.perf_counter() - started, resp.n_line)
    for key, value in resp.diagnostics.items():  # per-speed flags, e.g. spectral fall-backs
        if np.ndim(value) == 1 and np.asarray(value).dtype == bool and np.any(value):
            LOG.info("block %s: %s at %d of %d speeds", block.name, key,
                     int(np.count_nonzero(value)), speeds.size)
    return response_dataset(resp, speeds, model, names)


def response_dataset(resp, speeds, model, names) -> xr.Dataset:
    """The stage result in the layout of design.md §4."""
    n_speed, n_line = resp.frequencies.shape
    n_bearing = len(model.bearings)
    loads = resp.outputs["bearings"].reshape(n_speed, n_bearing, 6, n_line)
    positions = np.array([model.nodes[b.node].position for b in model.bearings]).reshape(-1, 3)
    one = {"units": "1"}
    data = {
        "frequency": (("speed", "line"), resp.frequencies, registry.attrs("frequency")),
        "mesh_order": (("line", "mesh"), resp.mesh_orders.astype(float),
                       registry.attrs("mesh_order")),
        "mesh_frequency": (("speed", "mesh"), resp.mesh_frequencies,
                           {"units": "Hz", "long_name": "mesh frequency fe"}),
        "bearing_load": (("speed", "bearing", "component", "line"), loads,
                         registry.attrs("bearing_load")),
        "dynamic_transmission_error": (("speed", "mesh", "line"), resp.dte,
                                       registry.attrs("dynamic_transmission_error")),
        "mesh_force": (("speed", "mesh", "line"), resp.mesh_force, registry.attrs("mesh_force")),
        "bearing_position": (("bearing", "xyz"), positions,
                             {"units": "m", "long_name": "housing-frame position of the "
                              "bearing node"}),
        "stable": ("speed", np.asarray(resp.stable, dtype=np.int8),
                   {**one, "long_name": "1: stable periodic steady state; 0: none (parametrically "
                    "unstable, or a time integration that did not become periodic; amplitudes "
                    "not valid)"}),
        "stability_reason": ("speed", np.array(resp.stability_reason, dtype=str),
                             {**one, "long_name": "why a speed was flagged"}),
        "stability_margin": ("speed", np.full(n_speed, np.nan) if resp.stability_margin is None
                             else np.asarray(resp.stability_margin, float),
                             registry.attrs("stability_margin")),
    }
    coords = {
        "speed": ("speed", speeds, registry.attrs("speed")),
        "line": ("line", np.arange(n_line, dtype=np.int32), registry.attrs("line")),
        "mesh": ("mesh", names, registry.attrs("mesh")),
        "bearing": ("bearing", [b.name for b in model.bearings], registry.attrs("bearing")),
        "component": ("component", list(COMPONENTS), registry.attrs("component")),
        "xyz": ("xyz", ["X", "Y", "Z"], {**one, "long_name": "housing-frame axis"}),
    }
    diagnostics = {k: v for k, v in resp.diagnostics.items()
                   if isinstance(v, int | float | str | bool | np.integer | np.floating)}
    attrs = {"solver": resp.method, "harmonics": int(resp.harmonics),
             "bearing_load_units": "Fx Fy Fz in N, Mx My Mz in N*m; load of the shaft on the "
             "housing; the 0 Hz line is the mean load",
             **{f"diagnostic_{k}": (v.item() if isinstance(v, np.generic) else v)
                for k, v in diagnostics.items()}}
    attrs = {k: (int(v) if isinstance(v, bool) else v) for k, v in attrs.items()}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point (see the module docstring)."""
    parser = stage_parser("pipeline.response", __doc__)
    parser.add_argument("--model", required=True, help="result of the model stage")
    args = parser.parse_args(argv)
    run_stage("response", args,
              lambda piece: compute_response(piece, read_dataset(args.model)), LOG)
    return 0


if __name__ == "__main__":
    sys.exit(main())
