"""Stage ``stiffness``: mesh stiffness k(T, θ₁) from the loaded STE (eq. 4–6).

With the STE at the driver torques T₁(1 − s), T₁, T₁(1 + s) from the ``ste`` stage, the
tangent mesh stiffness along the STE measuring direction is the central difference

    k(T₁, θ₁) = [T₁(1 + s) − T₁(1 − s)] / ( r [STE(T₁(1 + s), θ₁) − STE(T₁(1 − s), θ₁)] )

(eq. 5, read as the finite-difference form of eq. 4 with r = r_b1, or of eq. 6 with r = rm₁
for bevel pairs). The stage also keeps the loaded STE at T₁ (and, when the ste stage wrote
the analytic model's thin-slice loads, the slice form of eq. 5, ``face_stiffness``
k_j = ΔW_j/ΔSTE, with ``face_load`` W_j at T₁, for the distributed mesh element,
:mod:`pipeline.excitation.face`), and expresses both as Fourier
series in mesh order (:mod:`pipeline.signal.fourier`) so that speed enters only at the response
stage: at input speed N the mesh frequency is fe = z₁ N₁ / 60 with N₁ the driver's speed.

The lines are those the ste stage computed from the excitation's own STE function when it
wrote them (tables and synthetic signals: the lines of the interpolant, independent of
``ste.points_per_period``), else the DFT of the samples (analytic model). The file says how
converged they are: ``fourier_convergence`` (largest change of a stored line between two
refinements of the quadrature, or between the DFT of all samples and of every second one
over the orders below N/8, relative to the largest fluctuating line),
``fourier_nodes_per_period`` and the attribute ``fourier_method``. The mean stiffness and
STE are the lines of order 0, so that the mean system of the model stage and the lines of
the response agree.

Command line::

    python -m pipeline.stages.stiffness --ste results/.../ste/spur/T955.nc --slice JSON
        --code FINGERPRINT --output results/.../stiffness/spur/T955.nc
"""

from __future__ import annotations

import logging
import sys

import numpy as np
import xarray as xr

from pipeline import registry
from pipeline.cli import run_main, run_stage, stage_parser
from pipeline.excitation.lines import central_difference_stiffness
from pipeline.io import needs, read_dataset
from pipeline.signal.fourier import line_amplitudes, sampled_line_convergence

LOG = logging.getLogger("pipeline.stages.stiffness")

__all__ = ["StiffnessError", "central_difference_stiffness", "compute_stiffness",
           "fourier_lines"]

#: ``fourier_method`` attribute of lines from the DFT of the stored samples.
FOURIER_FROM_SAMPLES = "DFT of the samples; convergence from the DFT of every second sample"
#: A sampled-line convergence figure above this is warned about.
SAMPLED_WARNING = 1e-2


class StiffnessError(ValueError):
    """The STE does not give a positive mesh stiffness (numerical or physical trouble)."""


def fourier_lines(ste_ds: xr.Dataset, stiffness, loaded):
    """Orders, stiffness and STE lines, convergence figure, points per mesh period and method
    of a ste-stage result (module docstring)."""
    periods = int(ste_ds.attrs.get("mesh_periods", 1))
    if "mesh_stiffness_harmonic" in ste_ds:
        return (ste_ds["order"].values, ste_ds["mesh_stiffness_harmonic"].values,
                ste_ds["ste_harmonic"].values, float(ste_ds["fourier_convergence"]),
                float(ste_ds["fourier_nodes_per_period"]), ste_ds.attrs["fourier_method"])
    orders, k_lines = line_amplitudes(stiffness, periods)
    _, ste_lines = line_amplitudes(loaded, periods)
    figure = sampled_line_convergence(np.stack([stiffness, loaded]))
    if not figure <= SAMPLED_WARNING:
        LOG.warning("mesh %s: the DFT lines of %d samples per mesh period differ from those of "
                    "every second sample by %.2g of the largest fluctuating line: raise "
                    "ste.points_per_period", ste_ds.attrs.get("mesh"),
                    stiffness.size // periods, figure)
    return (orders, k_lines, ste_lines, figure, float(stiffness.size / periods),
            FOURIER_FROM_SAMPLES)


def compute_stiffness(ste_ds: xr.Dataset) -> xr.Dataset:
    """The ``stiffness`` stage from a ``ste`` stage result.

    Raises
    ------
    StiffnessError
        A non-positive or non-finite stiffness at some angle.
    """
    torques = ste_ds["driver_torque"].values
    ste = ste_ds["ste"].values
    radius = float(ste_ds["measuring_radius"])
    stiffness = central_difference_stiffness(torques, ste, radius)
    if not np.all(np.isfinite(stiffness)) or np.any(stiffness <= 0):
        bad = np.flatnonzero(~np.isfinite(stiffness) | (stiffness <= 0))[0]
        angle = float(ste_ds["pinion_angle"][bad])
        raise StiffnessError(
            f"mesh {ste_ds.attrs.get('mesh')}: the STE does not grow with torque at pinion angle "
            f"{np.degrees(angle):.5g} deg (k = {stiffness[bad]:.4g} N/m); check the excitation "
            f"data or ste.relative_torque_step"
        )
    loaded = ste[1]
    orders, k_lines, ste_lines, figure, nodes, method = fourier_lines(ste_ds, stiffness, loaded)
    LOG.info("mesh %s: mean stiffness %.6g N/m, peak-to-peak %.4g N/m, mean STE %.6g m; "
             "Fourier lines to mesh order %g, convergence %.2g (%s, %g points per mesh period)",
             ste_ds.attrs.get("mesh"), k_lines[0].real, np.ptp(stiffness), ste_lines[0].real,
             orders[-1], figure, method, nodes)
    scalar = {
        "mean_mesh_stiffness": float(k_lines[0].real),
        "mesh_stiffness_peak_to_peak": float(np.ptp(stiffness)),
        "mean_ste": float(ste_lines[0].real),
        "ste_peak_to_peak": float(np.ptp(loaded)),
        "fourier_convergence": figure,
        "fourier_nodes_per_period": nodes,
    }
    data = {
        "mesh_stiffness": ("pinion_angle", stiffness, registry.attrs("mesh_stiffness")),
        "ste": ("pinion_angle", loaded, registry.attrs("ste")),
        "mesh_stiffness_harmonic": ("order", k_lines, registry.attrs("mesh_stiffness_harmonic")),
        "ste_harmonic": ("order", ste_lines, registry.attrs("ste_harmonic")),
        "normal_load": ((), float(ste_ds["normal_load"][1]), registry.attrs("normal_load")),
    }
    data.update({name: ((), value, registry.attrs(name)) for name, value in scalar.items()})
    for name in ("measuring_radius", "input_torque", "pinion_teeth", "angle_span"):
        data[name] = ((), ste_ds[name].values, registry.attrs(name))
    if "iso_mesh_stiffness" in ste_ds:
        for name in ("iso_single_stiffness", "iso_mesh_stiffness"):
            data[name] = ((), ste_ds[name].values, registry.attrs(name))
        LOG.info("mesh %s: mean stiffness / ISO 6336-1 c_gamma_alpha b = %.3f (ISO gives the order "
                 "of magnitude, not the arbiter)", ste_ds.attrs.get("mesh"),
                 stiffness.mean() / float(ste_ds["iso_mesh_stiffness"]))
    coords = {}
    if "face_load" in ste_ds:
        face = ste_ds["face_load"].values
        with np.errstate(divide="ignore", invalid="ignore"):
            k_face = (face[2] - face[0]) / (ste[2] - ste[0])[:, None]
        data["face_stiffness"] = (("pinion_angle", "face_position"), k_face,
                                  registry.attrs("face_stiffness"))
        data["face_load"] = (("pinion_angle", "face_position"), face[1],
                             registry.attrs("face_load"))
        coords["face_position"] = ("face_position", ste_ds["face_position"].values,
                                   registry.attrs("face_position"))
    ds = xr.Dataset(
        data,
        coords={
            **coords,
            "pinion_angle": ("pinion_angle", ste_ds["pinion_angle"].values,
                             registry.attrs("pinion_angle")),
            "order": ("order", orders, registry.attrs("order")),
            "driver_torque": ((), float(torques[1]), registry.attrs("driver_torque")),
        },
        attrs={**{key: ste_ds.attrs[key] for key in ("mesh", "excitation_method", "gear_kind",
                                                     "mesh_periods") if key in ste_ds.attrs},
               "fourier_method": method},
    )
    return ds


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point of the stage (see the module docstring)."""
    parser = stage_parser("pipeline.stages.stiffness", __doc__)
    parser.add_argument("--ste", required=True, help="result of the ste stage")
    args = parser.parse_args(argv)
    run_stage("stiffness", args, lambda piece: compute_stiffness(
        read_dataset(args.ste, stage="ste", require=needs("stiffness", "ste"))), LOG)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, "stiffness"))
