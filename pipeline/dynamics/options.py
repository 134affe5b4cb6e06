"""Solver options: every choice of the dynamic response solvers, one name per choice.

The study's ``solver`` settings (config/schema.yaml ``solver``, docs/solvers.md §1) become one
:class:`SolverOptions` in the study layer (:func:`pipeline.study.solver.solver_options`); the
solvers (:func:`~pipeline.dynamics.harmonic_balance.solve_harmonic_balance`,
:func:`~pipeline.dynamics.newmark.solve_newmark`,
:func:`~pipeline.dynamics.spectral.solve_spectral`) read it and nothing else for these choices.
The defaults are those of the schema, the same for every solver:

- ``method``: which solver the response stage runs (``harmonic_balance``, ``newmark``,
  ``spectral_iteration``); a solver called directly ignores it;
- ``reduction``: ``modal`` (modes of the mean system plus the static residual; for Newmark
  modal coordinates) or ``direct`` (sparse solves of the full Z(ω); for Newmark the full
  sparse system), docs/solvers.md §2 and §4;
- ``harmonics`` N: lattice lines |k_m| ≤ N per mesh, solved (harmonic balance, spectral) or
  reported (Newmark) [1];
- ``shaft_harmonics`` J: shaft orders |j_s| ≤ J around every mesh line for excitations over
  one revolution; None: every shaft order the excitation carries; 0: none [1];
- ``gyroscopic``: the gyroscopic terms Ω_s G_s at each shaft's speed (False: left out);
- ``tolerance``: relative increment that stops the spectral iteration [1];
- ``steps_per_period``: Newmark time steps per period of the fastest mesh [1];
- ``richardson``: Newmark at ``steps_per_period`` and twice as many, extrapolated.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

__all__ = ["DEFAULT_OPTIONS", "METHODS", "REDUCTIONS", "SolverOptions"]

#: the solvers of the periodic response (schema ``solver.method``)
METHODS = ("harmonic_balance", "newmark", "spectral_iteration")
#: the receptance / integration spaces (schema ``solver.reduction``)
REDUCTIONS = ("modal", "direct")


def _integer(name: str, value, low: int) -> None:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
        raise ValueError(f"solver option {name} must be an integer ≥ {low}, got {value!r}")


@dataclass(frozen=True)
class SolverOptions:
    """The solver choices of one response (see the module docstring for each field).

    method : "harmonic_balance" | "newmark" | "spectral_iteration"
    reduction : "modal" | "direct"
    harmonics : N ≥ 1 [1]
    shaft_harmonics : J ≥ 0 or None [1]
    gyroscopic : include Ω_s G_s
    tolerance : > 0 [1]
    steps_per_period : ≥ 8 [1] (≥ 200 recommended, docs/solvers.md §4)
    richardson : Newmark Richardson extrapolation

    Raises ValueError naming the option for a value outside these.
    """

    method: str = "harmonic_balance"
    reduction: str = "modal"
    harmonics: int = 6
    shaft_harmonics: int | None = 3
    gyroscopic: bool = True
    tolerance: float = 1e-10
    steps_per_period: int = 200
    richardson: bool = False

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ValueError(f"solver option method must be one of {', '.join(METHODS)}, "
                             f"got {self.method!r}")
        if self.reduction not in REDUCTIONS:
            raise ValueError(f"solver option reduction must be 'modal' or 'direct', "
                             f"got {self.reduction!r}")
        _integer("harmonics", self.harmonics, 1)
        if self.shaft_harmonics is not None:
            _integer("shaft_harmonics", self.shaft_harmonics, 0)
        _integer("steps_per_period", self.steps_per_period, 8)
        for name in ("gyroscopic", "richardson"):
            if not isinstance(getattr(self, name), bool | np.bool_):
                raise ValueError(f"solver option {name} must be true or false, "
                                 f"got {getattr(self, name)!r}")
        tol = self.tolerance
        if isinstance(tol, bool) or not isinstance(tol, int | float | np.floating) \
                or not np.isfinite(tol) or tol <= 0:
            raise ValueError(f"solver option tolerance must be a positive number, got {tol!r}")

    def spin(self, shaft_speeds: Mapping[str, np.ndarray] | None
             ) -> dict[str, np.ndarray] | None:
        """The shaft speeds Ω_s [rad/s] the gyroscopic terms see: as given, or zero for every
        shaft when ``gyroscopic`` is False."""
        if shaft_speeds is None:
            return None
        scale = 1.0 if self.gyroscopic else 0.0
        return {k: np.asarray(v) * scale for k, v in shaft_speeds.items()}


#: the schema's defaults (config/schema.yaml ``solver``), the default of every solver
DEFAULT_OPTIONS = SolverOptions()
