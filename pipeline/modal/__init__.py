"""Modal analysis of the mean drive-train system (stage ``modes``, docs/modes.md §1).

Modules
-------
eigen       modes of (K̄, M): rigid modes set apart and reported, mass-normalised shapes
indicators  mesh strain-energy ratio ρ_j,m, strain/kinetic energy fractions, mode labels,
            bearing participation
campbell    complex modes over speed (projected basis or full state space), MAC tracking,
            whirl, mesh-frequency lines and the critical-speed table
figures     Campbell diagram, ρ bar chart, 3-D mode shapes (matplotlib Agg; import it
            explicitly: ``from pipeline.modal import figures``)
analysis    one call for the modes stage (:func:`modal_analysis`)

See README.md beside this file for the API, conventions and validation.
"""

from .analysis import ModalResult, modal_analysis
from .campbell import (
    Campbell,
    CriticalSpeed,
    campbell,
    critical_speeds,
    critical_table,
    speed_ratios,
)
from .eigen import ModalBasis, ModalError, band_top, mean_modes, rigid_basis
from .indicators import (
    ModeIndicators,
    critical_modes,
    mesh_energy_ratio,
    mesh_ratio_sum,
    mode_indicators,
)

__all__ = [
    "Campbell", "CriticalSpeed", "campbell", "critical_speeds", "critical_table",
    "band_top", "speed_ratios", "ModalBasis", "ModalError", "ModeIndicators",
    "ModalResult", "critical_modes", "mean_modes", "modal_analysis",
    "mesh_energy_ratio", "mesh_ratio_sum", "mode_indicators", "rigid_basis",
]
