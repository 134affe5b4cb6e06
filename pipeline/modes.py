"""Stage ``modes``: modes of the mean system, mode indicators, Campbell diagram, critical speeds.

For one case at one torque, the drive train is read from the ``model`` and ``basis`` stages'
files alone (:func:`pipeline.basis.damped_drive_train`: the exact record of the damped model,
checked against the stored matrices; the stage reads no train key of the configuration) and
the modal core (:mod:`pipeline.modal`) gives

- the modes of the mean system (K̄, M) up to ``modal.max_frequency`` (default: twice the
  highest mesh harmonic ``solver.harmonics`` · fe of the sweep, so that the response stage
  truncates with a known error) or ``modal.num_modes``, mass-normalised, with the rigid
  kinematic mode set apart: the basis stage's modes (:func:`pipeline.basis.stored_modes`),
  the same the response stage uses;
- per mode: the mesh strain-energy ratio ρ_j,m (docs/modes.md §2), strain-energy fractions of
  each shaft, bearing and mesh, kinetic-energy fractions, a label and the modal bearing loads;
- the Campbell diagram over ``modal.campbell_speeds_rpm`` (complex modes with gyroscopic
  terms at each shaft's own speed and the damping of the model), tracked by MAC, with whirl;
- the critical-speed table: every crossing h·fe_m = f_j within the sweep's speed range for
  h = 1 … ``modal.harmonics``, ranked by ρ_j,m.

Command line::

    python -m pipeline.modes --slice JSON --model results/.../model/T955.nc
        --basis results/.../basis/T955.nc --output ...nc
"""

from __future__ import annotations

import logging
import sys

import numpy as np
import xarray as xr

from pipeline import registry
from pipeline.basis import damped_drive_train, stored_modes
from pipeline.cli import run_stage, stage_parser
from pipeline.config import speed_block
from pipeline.fem import assembly
from pipeline.fem.static import mesh_frequency_per_rpm
from pipeline.io import read_dataset
from pipeline.modal.analysis import modal_analysis
from pipeline.modal.eigen import band_top
from pipeline.modal.figures import mode_shape_figure, save_figure

LOG = logging.getLogger("pipeline.modes")

#: default number of Campbell speeds from 0 to 1.2 × the top speed of the sweep
CAMPBELL_POINTS = 41


def sweep_speeds(blocks: list[dict]) -> np.ndarray:
    """Every input speed [rpm] of the sweep's blocks."""
    return np.concatenate([np.asarray(speed_block(b).speeds_rpm) for b in blocks])


def campbell_speeds(piece: dict) -> np.ndarray:
    """Campbell input speeds [rpm]: as configured, or 0 … 1.2 × the top sweep speed."""
    given = piece["modal"].get("campbell_speeds_rpm")
    if given:
        return np.asarray(sorted(given), dtype=float)
    top = sweep_speeds(piece["speeds_rpm"]).max()
    return np.linspace(0.0, 1.2 * top, CAMPBELL_POINTS)


def compute_modes(piece: dict, model_ds: xr.Dataset, basis_ds: xr.Dataset,
                  figure: str | None = None) -> xr.Dataset:
    """The ``modes`` stage for one config slice, its model-stage and basis-stage results;
    with ``figure`` (a PNG path), also draws the shapes of the (up to three) most critical
    modes."""
    built = damped_drive_train(model_ds, basis_ds)
    matrices = assembly.assemble(built.model)  # the basis file's physical damping
    teeth = {name: int(z) for name, z in zip(model_ds["mesh"].values,
                                              model_ds["pinion_teeth"].values, strict=True)}
    ratios_file = dict(zip(model_ds["shaft"].values.tolist(),
                           model_ds["shaft_speed_ratio"].values.tolist(), strict=True))
    per_rpm = mesh_frequency_per_rpm(built.model, ratios_file,
                                     [teeth[m.name] for m in built.model.meshes])
    modal = piece["modal"]
    sweep = sweep_speeds(piece["speeds_rpm"])
    limit = modal.get("max_frequency")
    count = modal.get("num_modes")
    if limit is None and count is None:
        limit = band_top(piece["harmonics"], per_rpm, sweep.max())
    # tracked modes: up to the top harmonic line of the table within the sweep (the projected
    # Campbell diagram is accurate while the basis reaches ≥ 2× that; pipeline.modal.campbell
    # warns in the job's log when it does not)
    needed = 1.05 * modal["harmonics"] * float(per_rpm.max()) * float(sweep.max())
    result = modal_analysis(matrices, built.model, built.input_node, frequency_limit=limit,
                            count=count, speeds_rpm=campbell_speeds(piece), driver_teeth=teeth,
                            harmonics=range(1, modal["harmonics"] + 1),
                            campbell_limit=needed,
                            input_sense=built.drive_sense[
                                built.model.nodes[built.input_node].shaft],
                            basis=stored_modes(basis_ds, limit, count))
    basis, indicators, diagram = result.basis, result.indicators, result.campbell
    LOG.info("%d modes up to %.6g Hz (%s), rigid: %s", basis.n_modes, basis.frequencies.max(),
             basis.method, basis.rigid_report)
    LOG.info("Campbell: %d speeds, %d tracked modes up to %.6g Hz", diagram.speeds_rpm.size,
             diagram.frequencies.shape[1], needed)
    criticals = [c for c in result.criticals
                 if sweep.min() <= c.input_speed_rpm <= sweep.max()]
    LOG.info("%d critical crossings within the sweep %.6g–%.6g rpm", len(criticals),
             sweep.min(), sweep.max())
    if figure is not None:
        critical_mode_figure(basis, matrices, built.model, indicators, criticals, figure)
    return modes_dataset(basis, indicators, diagram, criticals, matrices, per_rpm,
                         result.mesh_coverage)


def critical_mode_figure(basis, matrices, model, indicators, criticals, path: str,
                         count: int = 3, rho_min: float = 0.01) -> None:
    """Mode shapes of the ``count`` distinct modes of the critical-speed table with the largest
    mesh energy ratio (at least ``rho_min``), drawn on the drive train
    (:func:`pipeline.modal.figures`); without such crossings, the modes of largest ρ."""
    chosen: list[int] = []
    for crossing in criticals:
        mode = int(crossing.mean_mode)
        if crossing.rho >= rho_min and mode not in chosen and 0 <= mode < basis.n_modes:
            chosen.append(mode)
        if len(chosen) == count:
            break
    if not chosen:  # no crossing in the sweep: the modes with the largest mesh energy
        chosen = [int(j) for j in np.argsort(-indicators.mesh_ratio.max(axis=1))[:count]]
    save_figure(mode_shape_figure(basis, matrices, model, chosen, indicators), path)


def modes_dataset(basis, indicators, diagram, criticals, matrices, per_rpm,
                  coverage) -> xr.Dataset:
    """Collect the stage result (units and long names on everything)."""
    n_modes = basis.n_modes
    n_tracks = diagram.frequencies.shape[1]
    one = {"units": "1"}
    data = {
        "mean_natural_frequency": ("mode", basis.frequencies,
                                   {"units": "Hz", "long_name": "natural frequency of the mean "
                                    "system (no speed)"}),
        "mode_shape": (("dof", "mode"), basis.shapes,
                       {"units": "SI (m or rad per sqrt(kg))", "long_name":
                        "mass-normalised mode shape of the mean system"}),
        "rigid_mode_shape": (("dof", "rigid_mode"), basis.rigid_shapes,
                             {"units": "SI (m or rad per sqrt(kg))", "long_name":
                              "M-orthonormal zero-frequency (kinematic) motion"}),
        "mesh_energy_ratio": (("mesh", "mode"), indicators.mesh_ratio.T,
                              registry.attrs("mesh_energy_ratio")),
        "shaft_strain_energy": (("mode", "shaft"), indicators.shaft_strain,
                                {**one, "long_name": "strain-energy fraction in the shaft"}),
        "bearing_strain_energy": (("mode", "bearing"), indicators.bearing_strain,
                                  {**one, "long_name": "strain-energy fraction in the bearing"}),
        "kinetic_energy": (("mode", "shaft"), indicators.kinetic,
                           {**one, "long_name": "kinetic-energy fraction of the shaft"}),
        "motion_energy": (("mode", "shaft", "motion"), indicators.motion,
                          {**one, "long_name": "kinetic-energy fraction by motion type about "
                           "each shaft's axis"}),
        "modal_bearing_load": (("mode", "bearing", "component"), indicators.bearing_force,
                               {"units": "SI (N or N*m per unit modal amplitude)", "long_name":
                                "bearing load of the mode shape (shaft on housing)"}),
        "mode_label": ("mode", np.array(indicators.labels, dtype=str),
                       {**one, "long_name": "mode type and dominant shaft"}),
        "natural_frequency": (("speed", "track"), diagram.frequencies,
                              registry.attrs("natural_frequency")),
        "damping_ratio": (("speed", "track"), diagram.damping_ratios,
                          registry.attrs("damping_ratio")),
        "whirl_index": (("speed", "track"), diagram.whirl_index,
                        {**one, "long_name": "whirl index (+1 forward, -1 backward)"}),
        "whirl": (("speed", "track"), np.asarray(diagram.whirl, dtype=str),
                  {**one, "long_name": "whirl direction"}),
        "campbell_mesh_energy_ratio": (("speed", "track", "mesh"), diagram.mesh_ratio,
                                       {**one, "long_name": "mesh energy ratio of the complex "
                                        "mode"}),
        "tracking_mac": (("speed", "track"), diagram.mac,
                         {**one, "long_name": "MAC with the same mode at the previous speed"}),
        "tracked_mean_mode": (("speed", "track"), diagram.mean_mode.astype(np.int32),
                              {**one, "long_name": "mean-system mode with the largest share"}),
        "mesh_frequency_per_rpm": ("mesh", per_rpm, {"units": "Hz/rpm", "long_name":
                                   "mesh frequency per input rpm"}),
        "mesh_ratio_sum": ("mesh", indicators.mesh_ratio.sum(axis=0),
                           {**one, "long_name": "sum over the kept modes of the mesh energy "
                            "ratio (1 for all modes of a train free in torsion)"}),
        "mesh_coverage": ("mesh", coverage,
                          {**one, "long_name": "share of the mesh's static compliance captured "
                           "by the kept modes, sum_kept rho / (k D K+ D^T)"}),
    }
    rows = criticals
    data.update({
        "critical_speed": ("critical", np.array([c.input_speed_rpm for c in rows], float),
                           {"units": "rpm", "long_name": "input speed of the crossing "
                            "h fe_m = f_j"}),
        "critical_frequency": ("critical", np.array([c.frequency_hz for c in rows], float),
                               {"units": "Hz", "long_name": "frequency of the crossing"}),
        "critical_track": ("critical", np.array([c.track for c in rows], dtype=np.int32),
                           {**one, "long_name": "Campbell track of the crossing"}),
        "critical_mode": ("critical", np.array([c.mean_mode for c in rows], dtype=np.int32),
                          {**one, "long_name": "mean-system mode of the crossing (largest "
                           "share of the tracked complex mode)"}),
        "critical_mesh": ("critical", np.array([c.mesh for c in rows], dtype=str),
                          {**one, "long_name": "mesh of the crossing"}),
        "critical_harmonic": ("critical", np.array([c.harmonic for c in rows], dtype=np.int32),
                              {**one, "long_name": "mesh harmonic h of the crossing"}),
        "critical_mesh_energy_ratio": ("critical", np.array([c.rho for c in rows], float),
                                       {**one, "long_name": "mesh energy ratio rho_j,m"}),
        "critical_damping_ratio": ("critical", np.array([c.damping_ratio for c in rows], float),
                                   {**one, "long_name": "damping ratio of the mode"}),
        "critical_whirl": ("critical", np.array([c.whirl for c in rows], dtype=str),
                           {**one, "long_name": "whirl of the mode at the crossing"}),
        "critical_label": ("critical", np.array([c.label for c in rows], dtype=str),
                           {**one, "long_name": "mode label"}),
    })
    coords = {
        "mode": ("mode", np.arange(n_modes, dtype=np.int32), registry.attrs("mode")),
        "track": ("track", np.arange(n_tracks, dtype=np.int32),
                  {**one, "long_name": "Campbell track (complex mode followed over speed by "
                   "MAC, numbered at the first speed)"}),
        "rigid_mode": ("rigid_mode", np.arange(basis.rigid_shapes.shape[1], dtype=np.int32),
                       {**one, "long_name": "zero-frequency mode number"}),
        "dof": ("dof", np.arange(matrices.mass.shape[0], dtype=np.int32),
                {**one, "long_name": "global DoF index (node * 6 + DoF)"}),
        "speed": ("speed", diagram.speeds_rpm, registry.attrs("speed")),
        "mesh": ("mesh", list(indicators.mesh_names), registry.attrs("mesh")),
        "shaft": ("shaft", list(indicators.shaft_names), {**one, "long_name": "shaft name"}),
        "bearing": ("bearing", list(indicators.bearing_names), registry.attrs("bearing")),
        "component": ("component", list(registry.COMPONENTS), registry.attrs("component")),
        "motion": ("motion", ["axial", "bending", "torsional"], {**one, "long_name":
                   "motion type about the shaft axis"}),
        "critical": ("critical", np.arange(len(rows), dtype=np.int32),
                     {**one, "long_name": "critical crossing, ranked by mesh energy ratio"}),
    }
    attrs = {"frequency_limit_hz": float(basis.frequency_limit or np.nan),
             "eigen_method": basis.method, "max_residual": float(basis.residual),
             "rigid_report": basis.rigid_report, "campbell_method": diagram.method,
             "tracks": n_tracks}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point (see the module docstring)."""
    parser = stage_parser("pipeline.modes", __doc__)
    parser.add_argument("--model", required=True, help="result of the model stage")
    parser.add_argument("--basis", required=True, help="result of the basis stage")
    parser.add_argument("--figure", default=None, help="PNG of the critical mode shapes")
    args = parser.parse_args(argv)
    run_stage("modes", args,
              lambda piece: compute_modes(piece, read_dataset(args.model),
                                          read_dataset(args.basis), args.figure), LOG)
    return 0


if __name__ == "__main__":
    sys.exit(main())
