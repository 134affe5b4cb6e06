"""Stage ``modes``: modes of the mean system, mode indicators, Campbell diagram, critical speeds.

For one case at one torque, the drive train is read from the ``model`` and ``basis`` stages'
files alone (:func:`pipeline.stages.basis.damped_drive_train`: the exact record of the damped model,
checked against the stored matrices; the stage reads no train key of the configuration) and
the modal core (:mod:`pipeline.modal`) gives

- the modes of the mean system (K̄, M) up to ``modal.max_frequency`` (default: twice the
  highest mesh harmonic ``solver.harmonics`` · fe of the sweep, so that the response stage
  truncates with a known error) or ``modal.num_modes``, mass-normalised, with the rigid
  kinematic mode set apart: the basis stage's modes (:func:`pipeline.stages.basis.stored_modes`),
  the same the response stage uses;
- per mode: the mesh strain-energy ratio ρ_j,m (docs/modes.md §2), strain-energy fractions of
  each shaft, bearing and mesh, kinetic-energy fractions, a label and the modal bearing loads;
- the Campbell diagram over ``modal.campbell_speeds_rpm`` (complex modes with gyroscopic
  terms at each shaft's own speed and the damping of the model), tracked by MAC, with whirl,
  of the modes that matter: those a mesh line h·fe_m of the table can cross within the sweep
  and whose ρ_j,m reaches ``modal.track_energy_ratio`` (or the lowest ``modal.track_modes``),
  projected on the basis modes of :func:`pipeline.modal.campbell.campbell_basis_size` (up to
  ≥ 2× their highest frequency and an estimated truncation error ≤ 1e-5);
- the critical-speed table: every crossing h·fe_m = f_j within the sweep's speed range for
  h = 1 … ``modal.harmonics``, ranked by ρ_j,m.

Command line::

    python -m pipeline.stages.modes --slice JSON --model results/.../model/T955.nc
        --basis results/.../basis/T955.nc --output ...nc
"""

from __future__ import annotations

import logging
import sys

import numpy as np
import xarray as xr

from pipeline import numerics, registry
from pipeline.cli import run_main, run_stage, stage_parser
from pipeline.fem import assembly
from pipeline.fem.static import mesh_frequency_per_rpm
from pipeline.io import read_model_and_basis
from pipeline.modal.analysis import modal_analysis
from pipeline.modal.eigen import band_top
from pipeline.modal.figures import mode_shape_figure, save_figure
from pipeline.stages.basis import damped_drive_train, stored_modes

LOG = logging.getLogger("pipeline.stages.modes")

#: default number of Campbell speeds from 0 to 1.2 × the top speed of the sweep
CAMPBELL_POINTS = 41


def campbell_speeds(piece: dict) -> np.ndarray:
    """Campbell input speeds [rpm]: as configured, or 0 … 1.2 × the top sweep speed."""
    given = piece["modal"].get("campbell_speeds_rpm")
    if given:
        return np.asarray(sorted(given), dtype=float)
    return np.linspace(0.0, 1.2 * piece["sweep_rpm"][1], CAMPBELL_POINTS)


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
    low, high = (float(v) for v in piece["sweep_rpm"])
    limit = modal.get("max_frequency")
    count = modal.get("num_modes")
    if limit is None and count is None:
        limit = band_top(piece["harmonics"], per_rpm, high)
    # tracked modes: those a line of the table can cross with ρ ≥ modal.track_energy_ratio
    # (or the lowest modal.track_modes), on a basis of estimated truncation error ≤ 1e-5
    needed = 1.05 * modal["harmonics"] * float(per_rpm.max()) * high
    result = modal_analysis(matrices, built.model, built.input_node, frequency_limit=limit,
                            count=count, speeds_rpm=campbell_speeds(piece), driver_teeth=teeth,
                            harmonics=range(1, modal["harmonics"] + 1),
                            campbell_limit=needed,
                            input_sense=built.drive_sense[
                                built.model.nodes[built.input_node].shaft],
                            basis=stored_modes(basis_ds, limit, count),
                            track_energy_ratio=modal["track_energy_ratio"],
                            track_modes=modal.get("track_modes"),
                            sweep_rpm=(low, high))
    basis, indicators, diagram = result.basis, result.indicators, result.campbell
    LOG.info("%d modes up to %.6g Hz (%s), rigid: %s", basis.n_modes, basis.frequencies.max(),
             basis.method, basis.rigid_report)
    LOG.info("Campbell: %d speeds, %d tracked modes (mean modes %s; ρ ≥ %g or %s lowest) up to "
             "%.6g Hz on %d basis modes; lines up to %.6g Hz", diagram.speeds_rpm.size,
             diagram.frequencies.shape[1], sorted(set(diagram.mean_mode[0].tolist())),
             modal["track_energy_ratio"], modal.get("track_modes"),
             float(np.nanmax(diagram.frequencies, initial=0.0)), diagram.basis_modes, needed)
    criticals = [c for c in result.criticals
                 if low <= c.input_speed_rpm <= high]
    LOG.info("%d critical crossings within the sweep %.6g–%.6g rpm", len(criticals),
             low, high)
    if figure is not None:
        critical_mode_figure(basis, matrices, built.model, indicators, criticals, figure)
    return modes_dataset(basis, indicators, diagram, criticals, matrices, per_rpm,
                         result.mesh_coverage, modes_guards(diagram, model_ds.attrs))


def modes_guards(diagram, model_attrs) -> dict:
    """The modes file's guard attributes (:mod:`pipeline.numerics`), logged: Campbell points
    lost by the tracking (:func:`pipeline.numerics.lost_track_points`) and the tracking
    fall-back (``campbell_selection``: 1 when the diagram's note says the tracks are not
    the configured selection); with the model file's guards (``model_attrs``, its static
    condition number) carried over, so that the modes file of a torque holds every guard
    before the response."""
    lost = numerics.lost_track_points(diagram.frequencies, diagram.mac)
    total = diagram.frequencies.size
    carried = [{"attrs": {k: v for k, v in model_attrs.items() if k.startswith("guard_")},
                "tripped": [name for name, _, _ in numerics.tripped(model_attrs)]}]
    return numerics.collect(carried + [
        numerics.check("campbell_tracking", lost, lost > 0, LOG, "Campbell",
                       f"{lost} of {total} (speed, track) points; refine "
                       "modal.campbell_speeds_rpm"),
        numerics.check("campbell_selection", float(bool(diagram.note)), bool(diagram.note),
                       LOG, "Campbell", diagram.note),
    ])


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
                  coverage, guards: dict | None = None) -> xr.Dataset:
    """Collect the stage result (units and long names on everything; ``guards``: the
    attributes of :func:`modes_guards`)."""
    n_modes = basis.n_modes
    n_tracks = diagram.frequencies.shape[1]
    data = {
        "mean_natural_frequency": ("mode", basis.frequencies,
                                   registry.attrs("mean_natural_frequency")),
        "mode_shape": (("dof", "mode"), basis.shapes,
                       registry.attrs("mode_shape")),
        "rigid_mode_shape": (("dof", "rigid_mode"), basis.rigid_shapes,
                             registry.attrs("rigid_mode_shape")),
        "mesh_energy_ratio": (("mesh", "mode"), indicators.mesh_ratio.T,
                              registry.attrs("mesh_energy_ratio")),
        "shaft_strain_energy": (("mode", "shaft"), indicators.shaft_strain,
                                registry.attrs("shaft_strain_energy")),
        "bearing_strain_energy": (("mode", "bearing"), indicators.bearing_strain,
                                  registry.attrs("bearing_strain_energy")),
        "kinetic_energy": (("mode", "shaft"), indicators.kinetic,
                           registry.attrs("kinetic_energy")),
        "motion_energy": (("mode", "shaft", "motion"), indicators.motion,
                          registry.attrs("motion_energy")),
        "modal_bearing_load": (("mode", "bearing", "component"), indicators.bearing_force,
                               registry.attrs("modal_bearing_load")),
        "mode_label": ("mode", np.array(indicators.labels, dtype=str),
                       registry.attrs("mode_label")),
        "natural_frequency": (("speed", "track"), diagram.frequencies,
                              registry.attrs("natural_frequency")),
        "damping_ratio": (("speed", "track"), diagram.damping_ratios,
                          registry.attrs("damping_ratio")),
        "whirl_index": (("speed", "track"), diagram.whirl_index,
                        registry.attrs("whirl_index")),
        "whirl": (("speed", "track"), np.asarray(diagram.whirl, dtype=str),
                  registry.attrs("whirl")),
        "campbell_mesh_energy_ratio": (("speed", "track", "mesh"), diagram.mesh_ratio,
                                       registry.attrs("campbell_mesh_energy_ratio")),
        "tracking_mac": (("speed", "track"), diagram.mac,
                         registry.attrs("tracking_mac")),
        "tracked_mean_mode": (("speed", "track"), diagram.mean_mode.astype(np.int32),
                              registry.attrs("tracked_mean_mode")),
        "mesh_frequency_per_rpm": ("mesh", per_rpm, registry.attrs("mesh_frequency_per_rpm")),
        "mesh_ratio_sum": ("mesh", indicators.mesh_ratio.sum(axis=0),
                           registry.attrs("mesh_ratio_sum")),
        "mesh_coverage": ("mesh", coverage,
                          registry.attrs("mesh_coverage")),
    }
    rows = criticals
    data.update({
        "critical_speed": ("critical", np.array([c.input_speed_rpm for c in rows], float),
                           registry.attrs("critical_speed")),
        "critical_frequency": ("critical", np.array([c.frequency_hz for c in rows], float),
                               registry.attrs("critical_frequency")),
        "critical_track": ("critical", np.array([c.track for c in rows], dtype=np.int32),
                           registry.attrs("critical_track")),
        "critical_mode": ("critical", np.array([c.mean_mode for c in rows], dtype=np.int32),
                          registry.attrs("critical_mode")),
        "critical_mesh": ("critical", np.array([c.mesh for c in rows], dtype=str),
                          registry.attrs("critical_mesh")),
        "critical_harmonic": ("critical", np.array([c.harmonic for c in rows], dtype=np.int32),
                              registry.attrs("critical_harmonic")),
        "critical_mesh_energy_ratio": ("critical", np.array([c.rho for c in rows], float),
                                       registry.attrs("critical_mesh_energy_ratio")),
        "critical_damping_ratio": ("critical", np.array([c.damping_ratio for c in rows], float),
                                   registry.attrs("critical_damping_ratio")),
        "critical_whirl": ("critical", np.array([c.whirl for c in rows], dtype=str),
                           registry.attrs("critical_whirl")),
        "critical_label": ("critical", np.array([c.label for c in rows], dtype=str),
                           registry.attrs("critical_label")),
    })
    coords = {
        "mode": ("mode", np.arange(n_modes, dtype=np.int32), registry.attrs("mode")),
        "track": ("track", np.arange(n_tracks, dtype=np.int32),
                  registry.attrs("track")),
        "rigid_mode": ("rigid_mode", np.arange(basis.rigid_shapes.shape[1], dtype=np.int32),
                       registry.attrs("rigid_mode")),
        "dof": ("dof", np.arange(matrices.mass.shape[0], dtype=np.int32),
                registry.attrs("dof")),
        "speed": ("speed", diagram.speeds_rpm, registry.attrs("speed")),
        "mesh": ("mesh", list(indicators.mesh_names), registry.attrs("mesh")),
        "shaft": ("shaft", list(indicators.shaft_names), registry.attrs("shaft")),
        "bearing": ("bearing", list(indicators.bearing_names), registry.attrs("bearing")),
        "component": ("component", list(registry.COMPONENTS), registry.attrs("component")),
        "motion": ("motion", ["axial", "bending", "torsional"], registry.attrs("motion")),
        "critical": ("critical", np.arange(len(rows), dtype=np.int32),
                     registry.attrs("critical")),
    }
    attrs = {"frequency_limit_hz": float(basis.frequency_limit or np.nan),
             "eigen_method": basis.method, "max_residual": float(basis.residual),
             "rigid_report": basis.rigid_report, "campbell_method": diagram.method,
             "tracks": n_tracks, "campbell_basis_modes": diagram.basis_modes,
             "campbell_note": diagram.note, **(guards or {})}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point (see the module docstring)."""
    parser = stage_parser("pipeline.stages.modes", __doc__)
    parser.add_argument("--model", required=True, help="result of the model stage")
    parser.add_argument("--basis", required=True, help="result of the basis stage")
    parser.add_argument("--figure", default=None, help="PNG of the critical mode shapes")
    args = parser.parse_args(argv)
    run_stage("modes", args,
              lambda piece: compute_modes(piece, *read_model_and_basis(args.model, args.basis,
                                                                   "modes"), args.figure), LOG)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, "modes"))
