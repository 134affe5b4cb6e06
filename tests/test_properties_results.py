"""Property: a stage given a damaged copy of one of its real input files (a small run,
tests/result_chain.py) either runs or refuses it with a :class:`pipeline.io.ResultFileError`
naming that file (and the variable changed, when one was; or, for two inputs that no longer
agree, the other file and that one), or with a ``ConfigError``; never
another exception (issue #15 item 2).

Kind: property-based (hypothesis, derandomized: the same examples on every run); the outcome
is exact (the error's type, file and variable)."""

from __future__ import annotations

import shutil

import pytest
import xarray as xr
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from result_chain import (
    FILE_MUTATIONS,
    INPUTS,
    MAINS,
    VARIABLE_MUTATIONS,
    build_chain,
    mutate_file,
    mutate_variable,
)

from pipeline.config.errors import ConfigError
from pipeline.io import ResultFileError

SETTINGS = settings(max_examples=12, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])


@pytest.fixture(scope="module")
def chain(tmp_path_factory):
    chain = build_chain(tmp_path_factory.mktemp("chain"))
    names = {}
    for key, path in chain.files.items():
        with xr.open_dataset(path, engine="netcdf4", auto_complex=True) as ds:
            names[key] = sorted(str(n) for n in ds.variables)
    return chain, names


def _check(chain, names, stage, folder, data):
    """One example: damage one input of ``stage``, run it, classify the outcome."""
    chain_files, variables = chain, names
    key = data.draw(st.sampled_from([k for _, k in INPUTS[stage]]), label="input")
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir()
    copies = chain_files.copies(stage, folder)
    variable = None
    if data.draw(st.booleans(), label="whole file"):
        mutate_file(copies[key], data.draw(st.sampled_from(FILE_MUTATIONS), label="damage"))
    else:
        variable = data.draw(st.sampled_from(variables[key]), label="variable")
        kind = data.draw(st.sampled_from(VARIABLE_MUTATIONS), label="damage")
        if not mutate_variable(copies[key], variable, kind):
            variable = None   # the mutation does not apply: the copy is the chain's file
    try:
        assert MAINS[stage](chain_files.argv(stage, folder / "out.nc", copies)) == 0
    except ResultFileError as error:
        # the damaged copy, or (inputs that disagree) the other input, naming the copy
        assert error.file == str(copies[key]) or str(copies[key]) in error.reason, str(error)
        assert variable is None or error.variable in (variable, None) or \
            variable in error.reason, str(error)
        assert "\n" not in str(error)
    except ConfigError:
        pass


@pytest.mark.parametrize("stage", sorted(INPUTS))
def test_damaged_input_is_refused_by_name_or_harmless(chain, tmp_path, stage):
    files, names = chain

    @SETTINGS
    @given(data=st.data())
    def run(data):
        _check(files, names, stage, tmp_path / "example", data)

    run()
