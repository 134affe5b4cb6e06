"""Stage ``basis``: the physical damping and the mean-system modes of one case at one torque.

Between the ``model`` stage and the two stages that need modes, once per (case, torque) and
independent of the speed blocks:

1. the study's ``damping.rayleigh_stiffness`` and ``damping.modal_ratio`` become internal
   damping per element group (:func:`pipeline.study.damping.physical_damping`: β_g K_g per shaft,
   mesh and bearing, α_s M̃_s per shaft, the modal ratio fitted over the band below), added to
   the bearing and mesh damping the model file already holds (docs/equations.md §4);
2. the modes of the mean system (K̄, M) up to the band's top
   (:func:`pipeline.modal.eigen.mean_modes`, mass-normalised, rigid modes apart, residuals
   checked).

The band's top is :func:`pipeline.modal.eigen.band_top` of the sweep's top speed rounded up to
:data:`pipeline.study.slices.DAMPING_BAND_STEP_RPM` (``modal.max_frequency`` when given), so a speed
edit within that step reruns neither this stage nor any existing response. The ``modes``
stage keeps the basis modes up to its own limit (the sweep's exact top speed) and the
``response`` stage those up to its block's limit: both use the modes of this file, the same
modes the report shows (issue #12). Editing ``damping.modal_ratio`` reruns this stage and what
follows, never the model stage.

The file holds the damped drive train (attribute ``drive_train``, :mod:`pipeline.fem.record`)
and its damping matrix C (COO triplets ``damping_row/col/value``), the group coefficients and
the fit's diagnostics, and the modes (``natural_frequency``, ``mode_shape``,
``rigid_shape``).

Command line::

    python -m pipeline.stages.basis --slice JSON --code FINGERPRINT
        --model results/.../model/T955.nc
        --output results/.../basis/T955.nc
"""

from __future__ import annotations

import logging
import sys

import numpy as np
import xarray as xr

from pipeline import registry
from pipeline.cli import run_main, run_stage, stage_parser
from pipeline.fem import assembly, record, static
from pipeline.io import needs, read_dataset
from pipeline.modal.eigen import ModalBasis, band_top, mean_modes
from pipeline.stages.model import stored_drive_train, triplets
from pipeline.study import damping as physical
from pipeline.study.train import BuiltModel

LOG = logging.getLogger("pipeline.stages.basis")

__all__ = ["compute_basis", "damped_drive_train", "stored_modes"]


def compute_basis(piece: dict, model_ds: xr.Dataset,
                  modes_up_to: float | None = None) -> xr.Dataset:
    """The ``basis`` stage for one config slice (:func:`pipeline.study.slices.basis_slice`) and its
    model-stage result. ``modes_up_to`` [Hz] keeps modes beyond the band's top (the damping
    fit keeps the band): for studies of the modal truncation, e.g. a time integration on every
    mode."""
    built = stored_drive_train(model_ds)
    matrices = assembly.assemble(built.model)
    ratios = dict(zip(model_ds["shaft"].values.tolist(),
                      model_ds["shaft_speed_ratio"].values.tolist(), strict=True))
    per_rpm = static.mesh_frequency_per_rpm(built.model, ratios,
                                            model_ds["pinion_teeth"].values)
    band = piece["band"]
    top = band_top(band["harmonics"], per_rpm, band["top_speed_rpm"], band.get("max_frequency"))
    damping = piece["damping"]
    physical.check_damping({"damping": damping}, piece.get("case"))
    fit_top = top if damping["modal_ratio"] > 0 else None
    damped, beta, alpha, fit = physical.physical_damping(built.model, matrices, damping,
                                                         fit_top, piece.get("case"))
    matrices = assembly.assemble(damped)
    leak = physical.check_internal(damped, matrices.damping)
    if fit is not None:
        LOG.info("damping: %s", fit.summary())
    count = piece.get("num_modes")
    extent = top if modes_up_to is None else max(top, float(modes_up_to))
    basis = mean_modes(matrices, frequency_limit=extent, model=damped)
    if count is not None and basis.n_modes < count:
        basis = mean_modes(matrices, count=int(count), model=damped)
    LOG.info("%d modes up to %.6g Hz (band top %.6g Hz, %s), rigid: %s", basis.n_modes,
             basis.frequencies.max() if basis.n_modes else 0.0, top, basis.method,
             basis.rigid_report)
    return basis_dataset(damped, matrices, basis, extent, (beta, alpha, fit, leak))


def basis_dataset(damped: assembly.DriveTrain, matrices: assembly.SystemMatrices,
                  basis: ModalBasis, top: float, damping) -> xr.Dataset:
    """The ``basis`` stage result (module docstring)."""
    beta, alpha, fit, leak = damping
    data = dict(triplets("damping", matrices.damping))
    data["natural_frequency"] = ("mode", basis.frequencies,
                                 registry.attrs("natural_frequency"))
    data["mode_shape"] = (("dof", "mode"), basis.shapes, registry.attrs("mode_shape"))
    data["rigid_shape"] = (("dof", "rigid_mode"), basis.rigid_shapes,
                           registry.attrs("rigid_shape"))
    coords = {
        "dof": ("dof", np.arange(matrices.mass.shape[0], dtype=np.int32),
                registry.attrs("dof")),
        "mode": ("mode", np.arange(basis.n_modes, dtype=np.int32), registry.attrs("mode")),
        "rigid_mode": ("rigid_mode", np.arange(basis.rigid_shapes.shape[1], dtype=np.int32),
                       registry.attrs("rigid_mode")),
    }
    attrs = {"band_top": float(top), "modal_method": basis.method,
             "modal_residual": float(basis.residual), "rigid_report": basis.rigid_report,
             "expected_rigid": int(basis.expected_rigid), "complete": int(basis.complete),
             "drive_train": record.dumps(damped),
             "model_encoding": "drive_train: exact JSON record of the damped finite-element "
             "model (pipeline.fem.record); damping_* triplets: its damping matrix"}
    g_data, g_coords, g_attrs = physical.damping_variables(damped, beta, alpha, fit, leak)
    data.update(g_data)
    coords.update(g_coords)
    attrs.update(g_attrs)
    return xr.Dataset(data, coords=coords, attrs=attrs)


def damped_drive_train(model_ds: xr.Dataset, basis_ds: xr.Dataset) -> BuiltModel:
    """The model file's drive train with the basis file's damping: the damped record of the
    basis file, checked against the model file's M and K and the basis file's C
    (:class:`pipeline.stages.model.StoredModelError` when they do not belong together)."""
    return stored_drive_train(model_ds, record.loads(basis_ds.attrs["drive_train"]),
                              (("mass", model_ds, "model", "basis"),
                               ("stiffness", model_ds, "model", "basis"),
                               ("damping", basis_ds, "basis", "basis")))


def stored_modes(basis_ds: xr.Dataset, frequency_limit: float | None = None,
                 count: int | None = None) -> ModalBasis:
    """The basis file's modes up to ``frequency_limit`` [Hz] and at most ``count``, as a
    :class:`pipeline.modal.eigen.ModalBasis`. ValueError when the limit lies above the
    file's band (the basis stage must be rerun with a wider band)."""
    top = float(basis_ds.attrs["band_top"])
    if frequency_limit is not None and frequency_limit > top * (1 + 1e-12) \
            and not basis_ds.attrs["complete"]:
        raise ValueError(f"modes asked up to {frequency_limit:.6g} Hz but the basis file stops "
                         f"at its band top {top:.6g} Hz")
    freq = basis_ds["natural_frequency"].values
    keep = np.ones(freq.size, bool) if frequency_limit is None else freq <= frequency_limit
    idx = np.flatnonzero(keep)
    if count is not None:
        idx = idx[:count]
    omega = 2.0 * np.pi * freq[idx]
    return ModalBasis(
        frequencies=freq[idx], angular=omega, shapes=basis_ds["mode_shape"].values[:, idx],
        rigid_shapes=basis_ds["rigid_shape"].values, rigid_report=basis_ds.attrs["rigid_report"],
        expected_rigid=int(basis_ds.attrs["expected_rigid"]), frequency_limit=frequency_limit,
        count=count, method=basis_ds.attrs["modal_method"],
        residual=float(basis_ds.attrs["modal_residual"]),
        complete=bool(basis_ds.attrs["complete"]) and idx.size == freq.size)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point of the stage (see the module docstring)."""
    parser = stage_parser("pipeline.stages.basis", __doc__)
    parser.add_argument("--model", required=True, help="result of the model stage")
    args = parser.parse_args(argv)
    run_stage("basis", args, lambda piece: compute_basis(
        piece, read_dataset(args.model, stage="model", require=needs("basis", "model"))), LOG)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, "basis"))
