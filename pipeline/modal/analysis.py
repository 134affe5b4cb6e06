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
from dataclasses import dataclass

import numpy as np

from pipeline.fem.assembly import SystemMatrices
from pipeline.fem.model import DriveTrain

from .campbell import Campbell, CriticalSpeed, campbell, critical_speeds, speed_ratios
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
        so that the projected basis reaches ≥ 2× the tracked range)
    harmonics : mesh-frequency harmonics of the table
    method : Campbell solver, "projected" or "full"
    rho_min : leave crossings with ρ below this out of the table [1]
    input_sense : +1 if the input shaft turns positively about its axis vector, −1 if not
        (``operating.rotation``); the shaft speed ratios, and so the gyroscopic terms and
        the whirl senses, are signed spins per unit input speed
    basis : the mean-system modes when already solved on these matrices (the basis stage's,
        :func:`pipeline.stages.basis.stored_modes`); None solves them here
        (:func:`pipeline.modal.eigen.mean_modes` with ``frequency_limit`` and ``count``)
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
        diagram = campbell(matrices, model, basis, speeds_rpm, ratios, method=method,
                           frequency_limit=limit)
        if driver_teeth is not None:
            crit = critical_speeds(diagram, model, driver_teeth, harmonics, rho_min=rho_min,
                                   indicators=ind)
    return ModalResult(basis=basis, indicators=ind, ratios=ratios, mesh_ratio_total=total,
                       mesh_coverage=coverage, campbell=diagram, criticals=crit)
