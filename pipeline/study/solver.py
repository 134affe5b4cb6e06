"""The study's ``solver`` settings turned once into the typed solver options.

A case's ``solver`` mapping (config/schema.yaml ``solver``; the response slice's
``piece["solver"]``, :func:`pipeline.study.slices.response_slice`) holds every key after the
schema validation filled in the defaults (:func:`pipeline.config.load.validate_schema`), so
each key is read as it is, never with a fallback: the schema is the one place of the
defaults. The physics reads the :class:`~pipeline.dynamics.options.SolverOptions` only
(docs/solvers.md §1).
"""

from __future__ import annotations

from collections.abc import Mapping

from pipeline.dynamics.options import SolverOptions

__all__ = ["solver_options"]


def solver_options(piece_solver: Mapping) -> SolverOptions:
    """:class:`SolverOptions` of a validated ``solver`` mapping (every key present).

    Raises KeyError naming a missing key (a mapping that did not pass the schema) and
    ValueError naming an option outside its range (:class:`SolverOptions`).
    """
    return SolverOptions(
        method=piece_solver["method"],
        reduction=piece_solver["reduction"],
        harmonics=piece_solver["harmonics"],
        shaft_harmonics=piece_solver["shaft_harmonics"],
        gyroscopic=piece_solver["gyroscopic"],
        tolerance=piece_solver["tolerance"],
        steps_per_period=piece_solver["steps_per_period"],
        richardson=piece_solver["richardson"],
    )
