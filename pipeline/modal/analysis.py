"""One call for the ``modes`` stage: mean modes, indicators, Campbell diagram, critical speeds.

:func:`modal_analysis` chains :func:`pipeline.modal.eigen.mean_modes`,
:func:`pipeline.modal.indicators.mode_indicators`, :func:`pipeline.modal.campbell.campbell`
and :func:`pipeline.modal.campbell.critical_speeds`, and adds the truncation indicator of
docs/modes.md §2: the share of each mesh's static compliance captured by the kept
modes, Σ_kept ρ_j,m / (k̄_m D_m K̄⁺ D_mᵀ) (1 when every mode is kept; the residual
correction of the response stage covers the rest).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from pipeline.fem.assembly import SystemMatrices
from pipeline.fem.model import DriveTrain
from pipeline.fem.static import mesh_frequency_per_rpm

from .campbell import (
    Campbell,
    CriticalSpeed,
    campbell,
    critical_speeds,
    driver_teeth_in_order,
    frequency_bands,
    project,
    shaft_speeds,
    speed_ratios,
    tracked_selection,
)
from .eigen import ModalBasis, mean_modes
from .indicators import ModeIndicators, mesh_ratio_sum, mode_indicators


@dataclass(frozen=True, eq=False)
class ModalResult:
    """Everything the ``modes`` stage reports.

    Attributes
    ----------
    basis : mean-system modes
    indicators : energy indicators of those modes
    ratios : shaft speed per unit input speed [1] (empty without a single kinematic mode)
    mesh_ratio_total : (n_mesh,) exact Σ_j ρ_j,m over all modes, k̄ D K̄⁺ Dᵀ [1]
    mesh_coverage : (n_mesh,) Σ_kept ρ_j,m / ``mesh_ratio_total`` [1]
    campbell : Campbell diagram (None without speeds)
    criticals : crossings h·fe_m = f_j ranked by ρ (empty without speeds and teeth)
    """

    basis: ModalBasis
    indicators: ModeIndicators
    ratios: dict[str, float]
    mesh_ratio_total: np.ndarray
    mesh_coverage: np.ndarray
    campbell: Campbell | None
    criticals: tuple[CriticalSpeed, ...]


def modal_analysis(
    matrices: SystemMatrices,
    model: DriveTrain,
    input_node: int,
    frequency_limit: float | None = None,
    count: int | None = None,
    speeds_rpm: Sequence[float] | None = None,
    driver_teeth: Mapping[str, int] | Sequence[int] | None = None,
    campbell_limit: float | None = None,
    harmonics: Sequence[int] = (1, 2, 3),
    method: str = "projected",
    rho_min: float = 0.0,
    input_sense: int = 1,
    basis: ModalBasis | None = None,
    track_energy_ratio: float | None = None,
    track_modes: int | None = None,
    sweep_rpm: tuple[float, float] | None = None,
) -> ModalResult:
    """Modes, indicators and (with speeds) the Campbell diagram and critical-speed table.

    Parameters
    ----------
    matrices, model : assembled model and its drive train
    input_node : node of the input shaft (speed reference)
    frequency_limit : basis limit [Hz]; count : maximum number of modes
    speeds_rpm : input speeds [rpm] of the Campbell diagram (None: no diagram)
    driver_teeth : tooth counts of the driving gears (by mesh name or in mesh order)
    campbell_limit : tracked modes up to this frequency [Hz] (default: half the basis limit,
        so that the projected basis reaches ≥ 2× the tracked range); with no mode below it,
        the lowest modes up to the one of largest mesh energy ratio, said in the diagram's
        ``note`` (docs/modes.md §4)
    harmonics : mesh-frequency harmonics of the table
    method : Campbell solver, "projected" or "full"
    rho_min : leave crossings with ρ below this out of the table [1]
    input_sense : +1 if the input shaft turns positively about its axis vector, −1 if not
        (``operating.rotation``); the shaft speed ratios, and so the gyroscopic terms and
        the whirl senses, are signed spins per unit input speed
    basis : the mean-system modes when already solved on these matrices (the basis stage's,
        :func:`pipeline.stages.basis.stored_modes`); None solves them here
        (:func:`pipeline.modal.eigen.mean_modes` with ``frequency_limit`` and ``count``)
    track_energy_ratio : track only the modes a mesh line h·fe_m (h in ``harmonics``, input
        speeds in ``sweep_rpm``) can cross and whose ρ_j,m in that mesh is at least this
        [1] (:func:`pipeline.modal.campbell.tracked_modes`, on the basis modes of
        :func:`pipeline.modal.campbell.campbell_basis_size`); needs
        ``driver_teeth``. None: every mode up to ``campbell_limit``
    track_modes : track the lowest this many modes instead (same basis rule)
    sweep_rpm : (lowest, highest) input speed of the sweep [rpm] (default: the range of
        ``speeds_rpm``)
    """
    if basis is None:
        basis = mean_modes(matrices, frequency_limit=frequency_limit, count=count, model=model)
    ind = mode_indicators(basis, matrices, model)
    rigid = basis.rigid_shapes if basis.rigid_shapes.shape[1] else None
    total = mesh_ratio_sum(matrices, rigid)
    kept = ind.mesh_ratio.sum(axis=0)
    coverage = kept / np.where(total > 0, total, 1.0)
    if input_sense not in (1, -1):
        raise ValueError(f"input_sense must be +1 or -1, got {input_sense!r}")
    ratios = ({name: input_sense * r for name, r in speed_ratios(model, basis, input_node).items()}
              if basis.rigid_shapes.shape[1] == 1 else {})
    diagram, crit = None, ()
    if speeds_rpm is not None:
        if not ratios:
            raise ValueError("a Campbell diagram needs exactly one kinematic mode for the "
                             "shaft speed ratios")
        limit = campbell_limit
        if limit is None:
            limit = 0.5 * float(basis.frequencies[-1])
        if track_energy_ratio is None and track_modes is None and basis.n_modes and not np.any(
                basis.frequencies <= limit):
            # a sweep far below the first mode: the lowest modes up to the mesh mode
            count = int(np.argmax(ind.mesh_ratio.max(axis=1))) + 1
            diagram = _tracked_campbell(matrices, model, basis, ind, speeds_rpm, ratios,
                                        method, driver_teeth, harmonics, None, count, sweep_rpm)
            diagram = replace(diagram, note=(
                f"no mode at or below the Campbell limit {limit:.6g} Hz (the lowest is "
                f"{float(basis.frequencies[0]):.6g} Hz); tracked the lowest {count} mode(s), "
                f"up to the mode of largest mesh energy ratio (mode {count - 1}, "
                f"{float(basis.frequencies[count - 1]):.6g} Hz)"))
        elif track_energy_ratio is None and track_modes is None:
            diagram = campbell(matrices, model, basis, speeds_rpm, ratios, method=method,
                               frequency_limit=limit)
        else:
            diagram = _tracked_campbell(matrices, model, basis, ind, speeds_rpm, ratios,
                                        method, driver_teeth, harmonics, track_energy_ratio,
                                        track_modes, sweep_rpm)
        if driver_teeth is not None:
            crit = critical_speeds(diagram, model, driver_teeth, harmonics, rho_min=rho_min,
                                   indicators=ind)
    return ModalResult(basis=basis, indicators=ind, ratios=ratios, mesh_ratio_total=total,
                       mesh_coverage=coverage, campbell=diagram, criticals=crit)


def _tracked_campbell(matrices, model, basis, ind, speeds_rpm, ratios, method, driver_teeth,
                      harmonics, threshold, count, sweep_rpm) -> Campbell:
    """The Campbell diagram of the modes that matter (:func:`modal_analysis`'s
    ``track_energy_ratio`` / ``track_modes``)."""
    speeds = np.asarray(speeds_rpm, float)
    reduced = project(basis, matrices)
    bands = frequency_bands(basis, reduced, shaft_speeds(ratios, float(np.abs(speeds).max())))
    note = ""
    if count is not None:
        chosen = np.arange(min(int(count), basis.n_modes))
    else:
        if driver_teeth is None:
            raise ValueError("track_energy_ratio needs driver_teeth (the mesh lines)")
        per_rpm = mesh_frequency_per_rpm(model, ratios, driver_teeth_in_order(model,
                                                                            driver_teeth))
        sweep = (float(speeds.min()), float(speeds.max())) if sweep_rpm is None else sweep_rpm
        chosen, note = tracked_selection(bands, ind.mesh_ratio, per_rpm, sweep, harmonics,
                                         threshold)
    diagram = campbell(matrices, model, basis, speeds, ratios, method=method, modes=chosen,
                       tracked_top=float(bands[1][chosen].max()),
                       reduced=reduced if method == "projected" else None)
    return replace(diagram, note=note) if note else diagram
