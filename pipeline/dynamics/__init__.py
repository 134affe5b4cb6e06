"""Dynamic response of the geared drive train (docs/equations.md §1, docs/solvers.md §2).

Modules
-------
options           SolverOptions: every solver choice, one name per choice
model             linear system, mesh excitations, output operators, modal reduction (+ residual)
lattice           frequency lattice (mesh and shaft orders) and exact physical-line grouping
placement         excitation lines on the lattice (mesh and shaft orders, sidebands)
reduced_problem   speed-independent reduced balance on the lattice (coupling T, forcing f)
receptances       mesh and output receptances H, G of the mean system (modal or direct)
result            Response (line spectra), SolverTrouble, lines of a solved lattice
harmonic_balance  default solver: harmonic balance reduced to the mesh deflections
newmark           reference solver: Newmark average acceleration with Woodbury updates
spectral          spectral iterative method (Perret-Liaudet 1996) with direct fallback
stability         parametric stability at every speed (margin), screen, DOP853 Floquet
monodromy         Magnus Floquet monodromy of the reduced modal system
convergence       convergence checks (harmonics, modal truncation)
"""

from .convergence import ConvergenceReport, check_convergence
from .harmonic_balance import solve_harmonic_balance
from .model import (
    LinearSystem,
    MeshExcitation,
    ModalReduction,
    OutputOperator,
    bearing_output,
    displacement_output,
    linear_system,
    mesh_excitations,
    mesh_frequencies,
    modal_reduction,
)
from .monodromy import floquet_margin
from .newmark import solve_newmark
from .options import SolverOptions
from .result import Response, SolverTrouble
from .spectral import solve_spectral
from .stability import (
    ParametricInstability,
    check_stability,
    floquet_multipliers,
    stability_screen,
    unstable_speeds,
)

__all__ = [
    "ConvergenceReport", "LinearSystem", "MeshExcitation", "ModalReduction",
    "OutputOperator", "ParametricInstability", "Response", "SolverOptions", "SolverTrouble",
    "bearing_output",
    "check_convergence", "check_stability", "displacement_output", "floquet_margin",
    "floquet_multipliers", "linear_system",
    "mesh_excitations", "mesh_frequencies", "modal_reduction", "solve_harmonic_balance",
    "solve_newmark", "solve_spectral", "stability_screen", "unstable_speeds",
]
