"""Stage ``ste``: loaded static transmission error of one gear pair at T and T ± ΔT.

For one mesh of one case at one input torque T_in, the driver (pinion) carries
T₁ = T_in · (ratio through the train). The stage evaluates the loaded STE (eq. 2 for
cylindrical pairs, along the transverse line of action at the base radius r_b1; eq. 3 for
bevel pairs, at the mean radius rm₁) at the driver torques T₁(1 − s), T₁ and T₁(1 + s),
s = ``ste.relative_torque_step``, on ``ste.points_per_period`` pinion positions per mesh
period, for the excitation method of the mesh:

- ``synthetic``: a perfect linear mesh of the paper's section 5 stiffness signal,
  δ_s = W / k(θ₁) with W = T₁ / r (:mod:`pipeline.excitation.synthetic`);
- ``table``: STE of an external tooth-contact code, interpolated in angle and torque
  (:mod:`pipeline.excitation.table`);
- ``analytic``: the loaded tooth-contact model of :mod:`pipeline.gears.analytic` (teeth as
  variable-section beams with foundation and Hertzian compliance, load sharing, micro-geometry
  and errors; helical slices; spiral bevel through the virtual cylindrical pair). With pitch
  errors or runout the signal covers one pinion revolution (z₁ mesh periods).

Every mesh gets its gear and mesh summary (:mod:`pipeline.gears.summary`: diameters, centre
distance, contact ratios, bevel cone data, from the gears as the analytic model reads them,
whatever the method): logged as a table (so that an analyst placing shafts sees the centre
distance the gears need) and written into the file on a ``gear`` coordinate (driver, driven).
A synthetic or table mesh whose gears the analytic model refuses gets a warning instead.

For the ``table`` and ``synthetic`` methods, whose STE is a function of the angle (the
table's interpolant, the closed-form signals), the stage also computes the Fourier lines of
the stiffness of eq. 5 and of the loaded STE at T₁ from that function
(:func:`pipeline.excitation.lines.mesh_lines`: quadrature between the interpolant's
breakpoints, refined until converged), for mesh orders up to max(``points_per_period``/2, 64):
the stored curves keep ``points_per_period`` angles, the lines do not depend on it. The
stiffness stage uses these lines. The ``analytic`` model is too costly to resample: its lines
are those of its samples (stiffness stage).

Command line (what the Snakemake rule runs)::

    python -m pipeline.stages.ste --slice JSON --code FINGERPRINT --output results/.../T955.nc
        [--table path/to/table.csv]
"""

from __future__ import annotations

import logging
import math
import sys

import numpy as np
import xarray as xr

from pipeline import registry
from pipeline.cli import run_main, run_stage, stage_parser
from pipeline.excitation import lines as excitation_lines
from pipeline.excitation import synthetic
from pipeline.excitation import table as ste_table
from pipeline.gears import iso6336
from pipeline.gears.analytic import loaded_ste
from pipeline.gears.errors import GearGeometryError
from pipeline.gears.summary import format_summary, pair_summary, summary_variables
from pipeline.study.pair import AnalyticExcitation
from pipeline.study.ste_inputs import (
    MeasuringGeometry,
    SteInputs,
    SyntheticExcitation,
    TableExcitation,
    ste_inputs,
)

LOG = logging.getLogger("pipeline.stages.ste")


def angle_grid(pinion_teeth: int, points_per_period: int, mesh_periods: int = 1) -> np.ndarray:
    """Pinion angles [rad]: ``points_per_period`` per mesh period over ``mesh_periods`` periods,
    from 0, end point excluded."""
    count = points_per_period * mesh_periods
    return np.arange(count) * (2.0 * np.pi / pinion_teeth) * mesh_periods / count


def torque_levels(driver_torque: float, relative_step: float) -> np.ndarray:
    """Driver torques T₁(1 − s), T₁, T₁(1 + s) [N·m] of the central difference (eq. 5)."""
    return driver_torque * np.array([1.0 - relative_step, 1.0, 1.0 + relative_step])


def synthetic_ste(excitation: SyntheticExcitation, geom: MeasuringGeometry, torques,
                  angles) -> np.ndarray:
    """Loaded STE δ_s = W / k(θ₁) [m] (n_torques, n_angles) of a synthetic excitation at the
    driver torques ``torques`` [N·m] (W = T₁ / r) and pinion angles ``angles`` [rad]."""
    stiffness = synthetic.synthetic_stiffness(
        geom.driver_teeth * angles, excitation.mean_stiffness, excitation.orders,
        excitation.amplitudes, excitation.phases, excitation.waveform,
    )
    loads = np.asarray(torques)[:, None] / geom.measuring_radius
    return synthetic.linear_mesh_ste(loads, stiffness[None, :])


def analytic_ste(excitation: AnalyticExcitation, geom: MeasuringGeometry, torques,
                 points_per_period: int):
    """Loaded STE of the analytic tooth-contact model (:mod:`pipeline.gears.analytic`) at the
    driver torques ``torques`` [N·m], ``points_per_period`` pinion positions per mesh period.

    Returns the pinion angles [rad], the STE [m] (n_torques, n_angles), the number of mesh
    periods covered, and extra variables (tooth-pair loads and contact states) for the file.
    """
    pair = excitation.pair
    periods = geom.driver_teeth if pair.has_errors else 1
    angles = angle_grid(geom.driver_teeth, points_per_period, periods)
    result = loaded_ste(pair, torques, angles, excitation.options)
    if not math.isclose(result.reference_radius, geom.measuring_radius, rel_tol=1e-9):
        raise RuntimeError(f"analytic model radius {result.reference_radius} m differs from the "
                           f"measuring radius {geom.measuring_radius} m")
    extra = {
        "unloaded_ste": ("pinion_angle", result.unloaded_ste, registry.attrs("unloaded_ste")),
        "tooth_pair_load": (("driver_torque", "pinion_angle", "tooth_pair"), result.pair_load,
                            registry.attrs("tooth_pair_load")),
        "tooth_pair_in_contact": (("driver_torque", "pinion_angle", "tooth_pair"),
                                  result.in_contact.astype(np.int8),
                                  registry.attrs("tooth_pair_in_contact")),
        "tooth_pair_index": (("pinion_angle", "tooth_pair"), result.pair_index.astype(np.int32),
                             registry.attrs("tooth_pair_index")),
    }
    if excitation.face_resolved:
        extra["face_load"] = (("driver_torque", "pinion_angle", "face_position"),
                              result.face_load, registry.attrs("face_load"))
        extra["face_position"] = ("face_position", result.face_positions,
                                  registry.attrs("face_position"))
    info = {f"model_{k}": float(v) for k, v in result.info.items()
            if isinstance(v, int | float | np.floating | np.integer)}
    extra.update(iso_reference(pair, result.info))
    return angles, result.ste, periods, extra, info


def iso_reference(pair, info: dict) -> dict:
    """ISO 6336-1 single and mean mesh stiffness c′ b and c_γα b [N/m] of a cylindrical pair,
    reported beside the analytic model as a sanity check (empty for bevel pairs)."""
    if pair.kind == "spiral_bevel":
        return {}
    single = iso6336.single_stiffness(
        pair.teeth[0], pair.teeth[1], pair.profile_shift[0], pair.profile_shift[1],
        pair.helix_angle, pair.normal_pressure_angle, pair.dedendum_coefficient,
        tuple(m.youngs_modulus for m in pair.materials))
    mean = iso6336.mesh_stiffness(single, info["transverse_contact_ratio"])
    return {
        "iso_single_stiffness": ((), float(single * pair.face_width),
                                 registry.attrs("iso_single_stiffness")),
        "iso_mesh_stiffness": ((), float(mean * pair.face_width),
                               registry.attrs("iso_mesh_stiffness")),
    }


def gear_summary(inputs: SteInputs) -> tuple[dict, dict]:
    """The gear and mesh summary of the mesh (:func:`pipeline.gears.summary.pair_summary`),
    logged as a table, as dataset variables and coordinates (``gear``: driver, driven).

    For an analytic mesh a geometry the model refuses raises (the model would anyway); for
    a synthetic or table mesh, whose STE does not use the tooth geometry, it is a warning and
    no summary.
    """
    analytic = isinstance(inputs.excitation, AnalyticExcitation)
    if inputs.gear_pair is None:
        LOG.warning("mesh %s: no gear summary: the gears do not make a pair the analytic model "
                    "accepts", inputs.mesh)
        return {}, {}
    try:
        summary = pair_summary(inputs.gear_pair, inputs.gear_names)
    except (GearGeometryError, ValueError) as exc:
        if analytic:
            raise
        LOG.warning("mesh %s: no gear summary: %s", inputs.mesh, exc)
        return {}, {}
    LOG.info("%s", format_summary(summary, f"mesh {inputs.mesh}: gears and mesh"))
    variables = {name: (("gear",) if per_gear else (), np.asarray(value),
                        registry.attrs(name))
                 for name, (value, per_gear) in summary_variables(summary).items()}
    coords = {"gear": ("gear", np.array(inputs.gear_names, dtype=object),
                       registry.attrs("gear"))}
    return variables, coords


def compute_ste(piece: dict, table_path: str | None = None) -> xr.Dataset:
    """The ``ste`` stage for one config slice (see :func:`pipeline.study.slices.ste_slice`).

    The slice becomes its typed inputs once (:func:`pipeline.study.ste_inputs.ste_inputs`);
    the rest reads those only.

    Parameters
    ----------
    piece : dict
        The config slice.
    table_path : str, optional
        Resolved path of the STE table (method ``table``).

    Returns
    -------
    xarray.Dataset
        ``ste`` (driver_torque, pinion_angle) [m], ``normal_load`` [N], scalars.
    """
    inputs = ste_inputs(piece)
    geom, excitation = inputs.geometry, inputs.excitation
    points = inputs.points_per_period
    torques = torque_levels(inputs.driver_torque, inputs.relative_torque_step)
    periods = 1
    extra, info = {}, {}
    ste_at, kinks = None, ()
    if isinstance(excitation, AnalyticExcitation):
        angles, ste, periods, extra, info = analytic_ste(excitation, geom, torques, points)
    elif isinstance(excitation, TableExcitation):
        if table_path is None:
            raise ValueError("method table needs the table file path")
        table = ste_table.read_ste_table(table_path, geom.driver_teeth, excitation.angle_span,
                                         excitation.interpolation)
        periods = excitation.mesh_periods(geom.driver_teeth)
        angles = angle_grid(geom.driver_teeth, points, periods)
        ste = ste_table.interpolate_ste(table, torques, angles)

        def ste_at(theta):
            return ste_table.interpolate_ste(table, torques, theta)

        kinks = ste_table.breakpoints(table)
    else:
        angles = angle_grid(geom.driver_teeth, points)
        ste = synthetic_ste(excitation, geom, torques, angles)

        def ste_at(theta):
            return synthetic_ste(excitation, geom, torques, theta)
    LOG.info("mesh %s: method %s, driver torque %.6g N*m, %d angles over %d mesh period(s), "
             "STE peak-to-peak %.4g um", inputs.mesh, inputs.method, inputs.driver_torque,
             angles.size, periods, 1e6 * np.ptp(ste[1]))
    summary_vars, summary_coords = gear_summary(inputs)
    extra.update(summary_vars)
    attrs = {}
    if ste_at is not None:
        line_vars, attrs = definition_lines(inputs.mesh, ste_at, torques, geom, kinks, points,
                                            periods)
        extra.update(line_vars)
    ds = xr.Dataset(
        {
            "ste": (("driver_torque", "pinion_angle"), ste, registry.attrs("ste")),
            "normal_load": ("driver_torque", torques / geom.measuring_radius,
                            registry.attrs("normal_load")),
            "measuring_radius": ((), geom.measuring_radius, registry.attrs("measuring_radius")),
            "input_torque": ((), inputs.input_torque, registry.attrs("input_torque")),
            "pinion_teeth": ((), geom.driver_teeth, registry.attrs("pinion_teeth")),
            "angle_span": ((), 2.0 * np.pi * periods / geom.driver_teeth,
                           registry.attrs("angle_span")),
            **extra,
        },
        coords={
            "driver_torque": ("driver_torque", torques, registry.attrs("driver_torque")),
            "pinion_angle": ("pinion_angle", angles, registry.attrs("pinion_angle")),
            **summary_coords,
        },
        attrs={"mesh": inputs.mesh, "excitation_method": inputs.method, "gear_kind": geom.kind,
               "mesh_periods": periods, **attrs, **info},
    )
    return ds


def definition_lines(mesh: str, ste_at, torques, geom: MeasuringGeometry, kinks,
                     points_per_period: int, periods: int):
    """Lines of k (eq. 5) and of the STE at T₁ from the excitation's own STE function, as
    dataset variables on an ``order`` coordinate, and the file attributes saying how.

    Logs the convergence figure; warns when the quadrature stopped at its node limit.
    """
    span = 2.0 * np.pi * periods / geom.driver_teeth
    count = excitation_lines.line_count(points_per_period, periods)
    result = excitation_lines.mesh_lines(ste_at, torques, geom.measuring_radius, kinks, span,
                                         count)
    per_period = result.nodes / periods
    if result.converged:
        LOG.info("mesh %s: Fourier lines of the excitation up to mesh order %g converged to "
                 "%.2g of the largest fluctuating line (%d quadrature nodes per mesh period)",
                 mesh, (count - 1) / periods, result.convergence, per_period)
    else:
        LOG.warning("mesh %s: Fourier lines of the excitation changed by %.2g of the largest "
                    "fluctuating line at the quadrature's node limit (%d nodes per mesh "
                    "period); tolerance %.1g", mesh, result.convergence, per_period,
                    excitation_lines.LINE_TOLERANCE)
    orders = np.arange(count) / periods
    variables = {
        "mesh_stiffness_harmonic": ("order", result.amplitudes[0],
                                    registry.attrs("mesh_stiffness_harmonic")),
        "ste_harmonic": ("order", result.amplitudes[1], registry.attrs("ste_harmonic")),
        "fourier_convergence": ((), result.convergence, registry.attrs("fourier_convergence")),
        "fourier_nodes_per_period": ((), float(per_period),
                                     registry.attrs("fourier_nodes_per_period")),
        "order": ("order", orders, registry.attrs("order")),
    }
    return variables, {"fourier_method": FOURIER_FROM_DEFINITION}


#: ``fourier_method`` attribute of lines computed from the excitation's STE function.
FOURIER_FROM_DEFINITION = ("quadrature of the excitation's STE function between its "
                           "breakpoints, refined until converged")


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point of the stage (see the module docstring)."""
    parser = stage_parser("pipeline.stages.ste", __doc__)
    parser.add_argument("--table", default=None, help="STE table file (method table)")
    args = parser.parse_args(argv)
    run_stage("ste", args, lambda piece: compute_ste(piece, args.table), LOG)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, "ste"))
