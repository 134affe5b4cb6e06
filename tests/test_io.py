"""Result files: units refusal, complex round trip, provenance, atomic writes."""

from __future__ import annotations

import json
import os
import stat

import numpy as np
import pytest
import xarray as xr

from pipeline import __version__
from pipeline.canonical import canonical_json, config_hash
from pipeline.io import (
    NEEDS,
    SCHEMA,
    MissingUnitsError,
    Needs,
    RegistryError,
    ResultFileError,
    compatible_version,
    provenance,
    read_dataset,
    write_dataset,
)
from pipeline.registry import RESULTS, attrs
from pipeline.study.cases import format_torque


def _dataset(**overrides):
    lines = np.array([8e8 + 0j, -1j * 8e7, 1e6 + 2e6j])
    ds = xr.Dataset(
        {"mesh_stiffness_harmonic": ("order", lines, attrs("mesh_stiffness_harmonic"))},
        coords={"order": ("order", [0.0, 1.0, 2.0], attrs("order"))},
    )
    for name, value in overrides.items():
        ds[name] = value
    return ds


def test_complex_values_round_trip_with_provenance(tmp_path):
    piece = {"b": [1, 2.5], "a": {"z": "x"}}
    path = write_dataset(_dataset(), tmp_path / "x.nc", stage="stiffness", config_slice=piece,
                         code_fingerprint="abc")
    back = read_dataset(path)
    np.testing.assert_array_equal(back["mesh_stiffness_harmonic"].values,
                                  _dataset()["mesh_stiffness_harmonic"].values)
    info = provenance(back)
    assert info["pipeline_version"] == __version__
    assert json.loads(info["config_slice"]) == piece
    assert info["config_hash"] == config_hash(piece)
    assert info["code_fingerprint"] == "abc" and info["stage"] == "stiffness"
    assert back["order"].attrs["units"] == "1"


@pytest.mark.parametrize("mask, mode", [(0o022, 0o644), (0o002, 0o664), (0o077, 0o600)])
def test_result_files_honour_the_umask(tmp_path, mask, mode):
    """Kind: invariant (issue #13: NetCDF results were written 0600 by the atomic write while
    CSV and PNG files got 0644). A result gets the permissions a plain ``open()`` would give
    it under the user's umask."""
    old = os.umask(mask)
    try:
        path = write_dataset(_dataset(), tmp_path / "x.nc", stage="stiffness", config_slice={})
    finally:
        os.umask(old)
    assert stat.S_IMODE(path.stat().st_mode) == mode


def test_variable_without_units_is_refused_and_nothing_written(tmp_path):
    ds = _dataset(extra=("order", np.zeros(3), {"long_name": "no units here"}))
    with pytest.raises(MissingUnitsError, match="'extra' has no 'units'"):
        write_dataset(ds, tmp_path / "x.nc", stage="t", config_slice={})
    assert list(tmp_path.iterdir()) == []


def test_coordinate_without_long_name_is_refused(tmp_path):
    ds = _dataset()
    ds["order"].attrs.pop("long_name")
    with pytest.raises(MissingUnitsError, match="'order' has no 'long_name'"):
        write_dataset(ds, tmp_path / "x.nc", stage="t", config_slice={})


def test_registered_name_with_wrong_units_is_refused(tmp_path):
    ds = _dataset(ste=("order", np.zeros(3), {"units": "mm", "long_name": "STE"}))
    with pytest.raises(RegistryError, match="registry says 'm'"):
        write_dataset(ds, tmp_path / "x.nc", stage="t", config_slice={})


def test_unregistered_variable_is_refused_and_nothing_written(tmp_path):
    """Kind: invariant (issue #12 item 4): every result name goes through the registry; a
    variable with units and long name but an unregistered name is refused by name, before
    any file exists."""
    assert "not_a_result" not in RESULTS
    ds = _dataset(not_a_result=("order", np.zeros(3), {"units": "m", "long_name": "made up"}))
    with pytest.raises(RegistryError, match="'not_a_result' is not in the registry"):
        write_dataset(ds, tmp_path / "x.nc", stage="t", config_slice={})
    assert list(tmp_path.iterdir()) == []


def test_unregistered_coordinate_is_refused(tmp_path):
    """Kind: invariant: coordinates go through the registry like data variables."""
    ds = _dataset().assign_coords(not_an_axis=("not_an_axis", [0, 1],
                                               {"units": "1", "long_name": "made up"}))
    with pytest.raises(RegistryError, match="'not_an_axis' is not in the registry"):
        write_dataset(ds, tmp_path / "x.nc", stage="t", config_slice={})
    assert list(tmp_path.iterdir()) == []


def test_failed_write_leaves_no_partial_file(tmp_path):
    ds = _dataset()
    with pytest.raises(ValueError):
        write_dataset(ds, tmp_path / "x.nc", stage="t", config_slice={"bad": float("nan")})
    assert list(tmp_path.iterdir()) == []


def test_canonical_json_ignores_key_order():
    assert canonical_json({"b": 1, "a": {"d": 2, "c": 3}}) == '{"a":{"c":3,"d":2},"b":1}'
    assert config_hash({"b": 1, "a": 2}) == config_hash({"a": 2, "b": 1})


def test_registry_names_have_units_and_long_names():
    for name, entry in RESULTS.items():
        assert entry.units and entry.long_name, name


@pytest.mark.parametrize(("value", "label"), [(955.0, "955"), (512.5, "512.5"), (1e3, "1000")])
def test_torque_labels(value, label):
    assert format_torque(value) == label


# ------------------------------------------------------------------ reading checks (issue #15)


def _written(tmp_path, **overrides):
    return write_dataset(_dataset(**overrides), tmp_path / "k.nc", stage="stiffness",
                         config_slice={})


def test_read_checks_the_needed_variables_against_the_schema(tmp_path):
    """Kind: invariant. A written file with what a reader needs is returned unchanged; a need
    the file lacks is named (variable and file, one line, the rule to rerun)."""
    path = _written(tmp_path)
    wanted = Needs(("order", "mesh_stiffness_harmonic"))
    back = read_dataset(path, stage="stiffness", require=wanted)
    np.testing.assert_array_equal(back["order"].values, [0.0, 1.0, 2.0])
    with pytest.raises(ResultFileError) as info:
        read_dataset(path, stage="stiffness", require=Needs(("mean_mesh_stiffness",)))
    assert str(info.value) == (f"{path}: variable 'mean_mesh_stiffness': missing; delete it "
                               "and rerun snakemake to rebuild it (or: snakemake --forcerun "
                               "stiffness)")
    with pytest.raises(ResultFileError, match="variable 'fourier_method': attribute missing"):
        read_dataset(path, stage="stiffness", require=Needs((), attrs=("fourier_method",)))


def test_read_refuses_another_stage_and_an_unexpected_attribute(tmp_path):
    path = _written(tmp_path)
    with pytest.raises(ResultFileError, match="a result of the 'stiffness' stage, where one "
                       "of the 'model' stage is read"):
        read_dataset(path, stage="model")
    with pytest.raises(ResultFileError, match="variable 'mesh': attribute is None, expected "
                       "'spur'"):
        read_dataset(path, stage="stiffness", same={"mesh": "spur"})


def test_read_refuses_a_file_without_provenance(tmp_path):
    path = tmp_path / "foreign.nc"
    _dataset().to_netcdf(path, engine="netcdf4", auto_complex=True)
    assert read_dataset(path)["order"].size == 3     # no stage named: no checks
    with pytest.raises(ResultFileError, match="'stage': attribute missing: a NetCDF file not "
                       "written by this pipeline"):
        read_dataset(path, stage="stiffness")


def test_triplet_indices_must_lie_in_the_dof_dimension(tmp_path):
    """Kind: invariant (found by the damaged-file sweep: a shifted COO row reached scipy's
    ValueError 'index 348 exceeds matrix dimension 348')."""
    ds = xr.Dataset({"mass_row": ("mass_entry", np.array([0, 3], np.int32), attrs("mass_row"))},
                    coords={"dof": ("dof", np.arange(3, dtype=np.int32), attrs("dof"))})
    path = write_dataset(ds, tmp_path / "m.nc", stage="model", config_slice={})
    with pytest.raises(ResultFileError, match=r"'mass_row': indices outside \[0, 3\) of "
                       "dimension 'dof'"):
        read_dataset(path, stage="model", require=Needs(("mass_row",)))


@pytest.mark.parametrize("written, ok", [("0.1.0", True), ("0.1.7", True), ("0.2.0", False),
                                         ("1.1.0", False), ("", False)])
def test_compatible_version_is_major_and_minor(written, ok):
    """Kind: closed form (the rule of :func:`pipeline.io.compatible_version`)."""
    assert compatible_version(written, "0.1.3") is ok


def test_every_schema_entry_is_registered_with_its_units():
    """Kind: invariant. The reading schema checks units against the registry, so each of its
    names must be a registered result name, and every reader's need one of the schema's."""
    assert {n for fields in SCHEMA.values() for n in fields} <= set(RESULTS)
    for (_, stage), need in NEEDS.items():
        assert set(need.variables) | set(need.optional) <= set(SCHEMA[stage])
