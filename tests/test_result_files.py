"""Damaged, foreign and inconsistent result files are refused on read (issue #15 items 2, 4):
one :class:`pipeline.io.ResultFileError` line naming the file, the variable and the rebuild.

Kind: invariant (every check is exact: a refusal with a named file and variable, or the
stage's normal result)."""

from __future__ import annotations

import pytest
from result_chain import INPUTS, MAINS, build_chain, mutate_file, mutate_variable

from pipeline.io import SCHEMA, ResultFileError, needs, read_dataset


@pytest.fixture(scope="module")
def chain(tmp_path_factory):
    return build_chain(tmp_path_factory.mktemp("chain"))


def _refusal(chain, stage, key, folder, damage) -> ResultFileError:
    """Run ``stage`` with a copy of its input ``key`` damaged by ``damage(path)``; return
    the refusal after checking it names that copy, on one line, with the rebuild."""
    copies = chain.copies(stage, folder)
    damage(copies[key])
    with pytest.raises(ResultFileError) as info:
        MAINS[stage](chain.argv(stage, folder / "out.nc", copies))
    error = info.value
    assert error.file == str(copies[key])
    message = str(error)
    assert "\n" not in message and message.startswith(f"{copies[key]}:")
    assert "delete it and rerun snakemake to rebuild it" in message
    assert not (folder / "out.nc").exists()
    return error


@pytest.mark.parametrize("kind", ["truncate", "not_netcdf"])
def test_truncated_or_non_netcdf_file_is_named_with_its_rebuild(chain, tmp_path, kind):
    error = _refusal(chain, "basis", "model", tmp_path, lambda p: mutate_file(p, kind))
    assert error.variable is None
    assert "not a complete result of the model stage (" in str(error)
    assert str(error).endswith("(or: snakemake --forcerun model)")


@pytest.mark.parametrize("kind, variable, words", [
    ("no_provenance", "stage", "not written by this pipeline"),
    ("other_stage", "stage", "a result of the 'spectra' stage"),
    ("other_version", "pipeline_version", "'9.0.0'"),
])
def test_foreign_file_is_refused(chain, tmp_path, kind, variable, words):
    error = _refusal(chain, "response", "basis", tmp_path, lambda p: mutate_file(p, kind))
    assert error.variable == variable and words in str(error)


@pytest.mark.parametrize("kind, words", [
    ("delete", "missing"),
    ("dims", "dimensions ('mode', 'dof'), expected ('dof', 'mode')"),
    ("dtype", "dtype int64, expected kind 'f'"),
    ("units", "units 'furlong', expected 'SI (m or rad per sqrt(kg))'"),
    ("nan", "NaN or infinite values"),
])
def test_inconsistent_variable_is_named(chain, tmp_path, kind, words):
    error = _refusal(chain, "modes", "basis", tmp_path,
                     lambda p: mutate_variable(p, "mode_shape", kind))
    assert error.variable == "mode_shape" and words in str(error)
    assert f"variable 'mode_shape': {words}" in str(error)


def test_basis_of_another_model_is_refused_by_its_dof(chain, tmp_path):
    """The DoF coordinate of the basis file must be the model file's."""
    error = _refusal(chain, "response", "basis", tmp_path,
                     lambda p: mutate_variable(p, "dof", "shift"))
    assert error.variable == "dof" and "not of one run" in str(error)


def test_stiffness_file_of_another_mesh_is_refused(chain, tmp_path):
    copies = chain.copies("model", tmp_path)
    swapped = {"stiffness:spur": copies["stiffness:bevel"],
               "stiffness:bevel": copies["stiffness:spur"]}
    with pytest.raises(ResultFileError, match="variable 'mesh': attribute is 'bevel', "
                       "expected 'spur'"):
        MAINS["model"](chain.argv("model", tmp_path / "out.nc", swapped))


def test_missing_file_is_named(tmp_path):
    with pytest.raises(ResultFileError, match="no such result file"):
        read_dataset(tmp_path / "absent.nc", stage="model")


@pytest.mark.parametrize("reader", sorted(INPUTS))
def test_every_stage_reads_its_own_inputs_unchanged(chain, tmp_path, reader):
    """The checks refuse nothing the stages write: each reading stage runs on the chain's
    files (the needs are those of :data:`pipeline.io.NEEDS`, every one in the schema)."""
    for _, key in INPUTS[reader]:
        stage = key.split(":")[0]
        need = needs(reader, stage)
        assert set(need.variables) | set(need.optional) <= set(SCHEMA[stage])
    assert MAINS[reader](chain.argv(reader, tmp_path / "out.nc")) == 0


@pytest.mark.parametrize("stage, key, variable, words", [
    ("response", "model", "output_node", "indices outside [0, 58) of dimension 'dof' / 6"),
    ("response", "model", "stiffness_row", "indices outside [0, 348) of dimension 'dof'"),
    ("response", "model", "order", "values that do not increase from 0"),
    ("model", "stiffness:spur", "order", "values that do not increase from 0"),
])
def test_values_out_of_their_range_are_named(chain, tmp_path, stage, key, variable, words):
    """Found by the damaged-file sweep (tests/result_chain.py mutations, every needed
    variable): an index one past the end reached an IndexError (fem.static) or scipy's
    ValueError, orders shifted by one a 'K_0 must be > 0' ValueError of the dynamics."""
    error = _refusal(chain, stage, key, tmp_path, lambda p: mutate_variable(p, variable, "shift"))
    assert error.variable == variable and words in str(error)


def test_rigid_shapes_of_another_model_are_refused(chain, tmp_path):
    """Found by the damaged-file sweep: a shifted rigid shape reached the ValueError 'load is
    not self-equilibrated' of fem.static in the modes stage."""
    error = _refusal(chain, "modes", "basis", tmp_path,
                     lambda p: mutate_variable(p, "rigid_shape", "shift"))
    assert error.variable == "rigid_shape" and "not rigid motions" in str(error)


@pytest.mark.parametrize("case", ["designed", "tabulated"])
def test_every_kind_of_excitation_passes_the_checks(tmp_path, case):
    """The analytic (tooth contact, a face-resolved bevel mesh: thin-slice variables, no
    Fourier lines in the ste file) and the table excitations' files pass every reader's
    checks through the command lines, spectra included (the needs were first measured on
    the synthetic case only: the analytic ste file lacks ``fourier_convergence``)."""
    chain = build_chain(tmp_path, case)
    assert MAINS["spectra"](chain.argv("spectra", tmp_path / "spectra.nc")) == 0
