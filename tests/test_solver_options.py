"""The solver options (pipeline.dynamics.options.SolverOptions, docs/solvers.md §1): one name per
choice, the schema's defaults, the same lattice for every solver."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp

from pipeline.config.load import DEFAULT_CONFIG_PATH, load_schema, load_yaml
from pipeline.dynamics import MeshExcitation, linear_system, solve_harmonic_balance
from pipeline.dynamics.newmark import solve_newmark
from pipeline.dynamics.options import DEFAULT_OPTIONS, METHODS, REDUCTIONS, SolverOptions
from pipeline.dynamics.spectral import solve_spectral
from pipeline.study.cases import prepare_study
from pipeline.study.solver import solver_options

SCHEMA_SOLVER = load_schema()["properties"]["solver"]["properties"]


def oscillator():
    """x″ + 0.1x′ + k(t)x = k(t)s(t), k = 1 + 0.15 cos Ωt, s = 1 + 0.1 cos Ωt (a one-DoF
    'mesh', D = [1], k̄ = 1; tests/dynamics/test_sdof.py)."""
    system = linear_system([[1.0]], [[1.0]], [[0.1]], [[1.0]], [1.0])
    return system, [MeshExcitation([1.0], [1.0, 0.15], [1.0, 0.1])]


def test_every_option_is_a_schema_key_with_its_default():
    """Kind: invariant (exact comparison). The fields of SolverOptions are the keys of the
    schema's ``solver`` object, one name per choice, and their defaults are the schema's;
    the enumerations are the schema's."""
    fields = {f.name: f.default for f in dataclasses.fields(SolverOptions)}
    assert set(fields) == set(SCHEMA_SOLVER)
    assert fields == {k: v["default"] for k, v in SCHEMA_SOLVER.items()}
    assert list(METHODS) == SCHEMA_SOLVER["method"]["enum"]
    assert list(REDUCTIONS) == SCHEMA_SOLVER["reduction"]["enum"]
    assert DEFAULT_OPTIONS == SolverOptions()


def test_options_of_the_default_study_are_the_schema_defaults():
    """Kind: invariant (exact comparison). Every case of the default study (config/config.yaml
    sets no solver key away from its default) gives the schema defaults through the study
    layer's conversion, read with [key] from the validated mapping."""
    study = prepare_study(load_yaml(DEFAULT_CONFIG_PATH), DEFAULT_CONFIG_PATH.parent)
    expected = SolverOptions(**{k: v["default"] for k, v in SCHEMA_SOLVER.items()})
    for case in study.cases.values():
        assert solver_options(case.config["solver"]) == expected, case.name


def test_a_mapping_that_skipped_the_schema_is_refused():
    """Kind: input check. No fallback restates a default: a missing key is a KeyError
    naming it."""
    piece = {k: v["default"] for k, v in SCHEMA_SOLVER.items()}
    del piece["tolerance"]
    with pytest.raises(KeyError, match="tolerance"):
        solver_options(piece)


@pytest.mark.parametrize("name, value", [
    ("method", "fast"), ("reduction", "full"), ("harmonics", 0), ("harmonics", 2.5),
    ("shaft_harmonics", -1), ("gyroscopic", "yes"), ("tolerance", 0.0),
    ("tolerance", float("nan")), ("steps_per_period", 4), ("richardson", 1),
])
def test_bad_values_raise_naming_the_option(name, value):
    """Kind: input check. A value outside an option's range is a ValueError naming it."""
    with pytest.raises(ValueError, match=f"solver option {name} "):
        SolverOptions(**{name: value})


def test_harmonic_balance_newmark_and_spectral_report_the_same_lattice():
    """Kind: invariant (exact comparison of the lattice). Given the same options (here the
    defaults, and N = 4), the three solvers report the same lines: the same harmonic count
    and mesh orders; before the options the Newmark default was N = 3 against 6."""
    system, meshes = oscillator()
    fe = np.array([0.08, 0.12])
    for options in (DEFAULT_OPTIONS, SolverOptions(harmonics=4, steps_per_period=64)):
        hb = solve_harmonic_balance(system, meshes, fe, options=options, stability="none")
        nm = solve_newmark(system, meshes, fe, options=options, stability="none",
                           transient_time_constants=2.0)
        sp = solve_spectral(system, meshes, fe, options=options, stability="none")
        assert hb.harmonics == nm.harmonics == sp.harmonics == options.harmonics
        np.testing.assert_array_equal(hb.mesh_orders, nm.mesh_orders)
        np.testing.assert_array_equal(hb.mesh_orders, sp.mesh_orders)
        assert hb.n_line == options.harmonics + 1       # one-sided lines 0, fe, …, N fe


def test_no_gyroscopic_option_is_zero_shaft_speed():
    """Kind: second method (exact). ``gyroscopic=False`` solves as if every shaft stood
    still in the gyroscopic terms: the same lines as zero shaft speeds with the option on,
    and not those at speed (two DoFs coupled by a skew G)."""
    g = sp.csr_matrix([[0.0, 0.3], [-0.3, 0.0]])
    system = linear_system(np.eye(2), [[1.0, 0.0], [0.0, 1.5]], 0.05 * np.eye(2),
                           [[1.0, 0.5]], [0.4], gyroscopic={"s": g})
    meshes = [MeshExcitation([1.0, 0.5], [0.4, 0.06], [1.0, 0.1])]
    fe = [0.15]
    speeds = {"s": np.array([2.0])}
    for reduction in REDUCTIONS:
        options = SolverOptions(reduction=reduction)
        off = solve_harmonic_balance(system, meshes, fe,
                                     options=dataclasses.replace(options, gyroscopic=False),
                                     shaft_speeds=speeds, stability="none")
        still = solve_harmonic_balance(system, meshes, fe, options=options,
                                       shaft_speeds={"s": np.array([0.0])}, stability="none")
        spun = solve_harmonic_balance(system, meshes, fe, options=options,
                                      shaft_speeds=speeds, stability="none")
        np.testing.assert_array_equal(off.dte, still.dte)
        assert np.abs(spun.dte - still.dte).max() > 1e-3 * np.abs(still.dte).max()
