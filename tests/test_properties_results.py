"""Property: a stage given a damaged copy of one of its real input files (a small run,
tests/result_chain.py: the file cut or replaced, its provenance dropped or changed, one
variable deleted, transposed, cast, given other units, a NaN or shifted values, or one
attribute deleted) either runs or refuses it with a :class:`pipeline.io.ResultFileError`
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
    drop_attribute,
    mutate_file,
    mutate_variable,
)

from pipeline.config.errors import ConfigError
from pipeline.io import ResultFileError
from pipeline.stages.model import StoredModelError

SETTINGS = settings(max_examples=20, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])


@pytest.fixture(scope="module")
def chain(tmp_path_factory):
    chain = build_chain(tmp_path_factory.mktemp("chain"))
    names = {}
    for key, path in chain.files.items():
        with xr.open_dataset(path, engine="netcdf4", auto_complex=True) as ds:
            names[key] = (sorted(str(n) for n in ds.variables), sorted(ds.attrs))
    return chain, names


def _check(chain, names, stage, folder, data):
    """One example: damage one input of ``stage``, run it, classify the outcome."""
    chain_files, variables = chain, names
    key = data.draw(st.sampled_from([k for _, k in INPUTS[stage]]), label="input")
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir()
    copies = chain_files.copies(stage, folder)
    variable = None
    what = data.draw(st.sampled_from(("file", "variable", "attribute")), label="what")
    if what == "file":
        mutate_file(copies[key], data.draw(st.sampled_from(FILE_MUTATIONS), label="damage"))
    elif what == "variable":
        variable = data.draw(st.sampled_from(variables[key][0]), label="variable")
        kind = data.draw(st.sampled_from(VARIABLE_MUTATIONS), label="damage")
        if not mutate_variable(copies[key], variable, kind):
            variable = None   # the mutation does not apply: the copy is the chain's file
    else:
        variable = data.draw(st.sampled_from(variables[key][1]), label="attribute")
        drop_attribute(copies[key], variable)
    try:
        assert MAINS[stage](chain_files.argv(stage, folder / "out.nc", copies)) == 0
    except ResultFileError as error:
        # the damaged copy, or (inputs that disagree) the other input, naming the copy
        assert error.file == str(copies[key]) or str(copies[key]) in error.reason, str(error)
        assert variable is None or error.variable in (variable, None) or \
            variable in error.reason, str(error)
        assert "\n" not in str(error)
    except StoredModelError as error:
        # the model and basis files' own check that the stored drive train reproduces their
        # matrices (a changed triplet value): it names the damaged file and the stage to rerun
        assert str(copies[key]) in str(error) and "rerun the" in str(error), str(error)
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
