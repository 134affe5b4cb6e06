"""The gear and mesh summary in the ste stage: its log table and its variables in the file
(default study, case ``optimal``, synthetic meshes)."""

from __future__ import annotations

import copy
import logging

import pytest

from pipeline import registry
from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.gears.summary import pair_summary
from pipeline.io import read_dataset, write_dataset
from pipeline.stages.ste import compute_ste
from pipeline.study.cases import prepare_study
from pipeline.study.slices import ste_slice
from pipeline.study.ste_inputs import ste_inputs


@pytest.fixture(scope="module")
def pieces():
    study = prepare_study(load_yaml(DEFAULT_CONFIG_PATH), DEFAULT_CONFIG_PATH.parent)
    case = study.case("optimal")
    return {mesh: ste_slice(case, mesh, "955") for mesh in case.meshes}


def test_ste_file_carries_the_summary_with_units(pieces, tmp_path, caplog):
    """End to end of the stage: the written file holds the summary on a ``gear`` coordinate
    (driver, driven) with the registry's units, equal (exactly) to the summary of the stage's
    typed inputs; the log shows the table with the centre distance in mm."""
    for mesh, piece in pieces.items():
        with caplog.at_level(logging.INFO, logger="pipeline.stages.ste"):
            ds = compute_ste(piece)
        path = write_dataset(ds, tmp_path / f"{mesh}.nc", stage="ste", config_slice=piece)
        back = read_dataset(path)
        inputs = ste_inputs(piece)
        summary = pair_summary(inputs.gear_pair, inputs.gear_names)
        assert list(back["gear"].values) == [piece["mesh_config"]["driver"],
                                             piece["mesh_config"]["driven"]]
        for name in ("reference_diameter", "tip_diameter", "root_diameter", "base_diameter",
                     "centre_distance", "transverse_contact_ratio", "overlap_ratio"):
            assert back[name].attrs["units"] == registry.lookup(name).units
        assert float(back["centre_distance"]) == summary.centre_distance
        assert float(back["tip_diameter"][1]) == summary.gears[1].tip_diameter
        assert ("pitch_angle" in back) == (mesh == "bevel")
        assert f"mesh {mesh}: gears and mesh" in caplog.text
        assert f"{summary.centre_distance * 1e3:.3f}" in caplog.text
    assert "centre distance a_w [mm]             168.000" in caplog.text


def test_refused_geometry_of_a_synthetic_mesh_is_a_warning(pieces, caplog):
    """A synthetic mesh does not use the tooth geometry: gears the analytic model refuses
    (profile shifts that point the teeth) give a warning and no summary, and the STE is the
    same as with valid gears (exact)."""
    piece = copy.deepcopy(pieces["spur"])
    for role in ("driver", "driven"):
        piece["gears"][role]["profile_shift"] = 1.5
    with caplog.at_level(logging.WARNING, logger="pipeline.stages.ste"):
        ds = compute_ste(piece)
    assert "no gear summary" in caplog.text
    assert "centre_distance" not in ds and "gear" not in ds.coords
    assert (ds["ste"].values == compute_ste(pieces["spur"])["ste"].values).all()
