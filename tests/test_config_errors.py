"""Study configurations at the edge of the checks: what must pass (the default study, numbers
without a dot, a full bearing matrix, bevel axes within the apex tolerance) and how cases merge.
The bad inputs themselves are the corpus of ``tests/bad_inputs`` (``tests/test_bad_inputs.py``)."""

from __future__ import annotations

import copy

import pytest

from pipeline.config.load import BASE_CASE, DEFAULT_CONFIG_PATH
from pipeline.study.cases import prepare_study

from support import default_config, linear_table, run_snakemake, write_yaml


def test_default_study_is_valid():
    """The default study passes every check, with no plausibility warning, and has the paper's
    two cases (and the designed one)."""
    study = prepare_study(default_config(), DEFAULT_CONFIG_PATH.parent)
    assert study.warnings == ()
    assert sorted(study.cases) == ["designed", "optimal", "realistic"]
    for case in study.cases.values():
        assert len(case.config["bearings"]) == 8
        assert len(case.config["shafts"]) == 3
        assert len(case.torques) >= 3 and len(case.speed_blocks) >= 2


def test_study_without_cases_has_a_base_case():
    c = default_config()
    c.pop("cases")
    study = prepare_study(c, DEFAULT_CONFIG_PATH.parent)
    assert list(study.cases) == [BASE_CASE]


def test_cases_deep_merge_and_method_switch_replaces_excitation(tmp_path):
    """Mappings merge, lists replace; a new excitation method replaces the block whole."""
    c = default_config()
    linear_table(tmp_path / "t.csv", 23, [500.0, 2500.0])
    c["cases"]["optimal"] = {"meshes": {"bevel": {"excitation": {"method": "table",
                                                                  "file": "t.csv"}}},
                             "damping": {"modal_ratio": 0.03}}
    study = prepare_study(c, tmp_path)
    merged = study.case("optimal").config
    assert merged["meshes"]["bevel"]["excitation"]["method"] == "table"
    assert "mean_stiffness" not in merged["meshes"]["bevel"]["excitation"]
    assert merged["damping"]["modal_ratio"] == 0.03
    assert merged["damping"]["mesh_ratio"] == c["damping"]["mesh_ratio"]
    assert merged["meshes"]["spur"]["excitation"]["harmonics"] == [
        {"order": 1, "amplitude": 0.1, "phase_deg": 0.0}]  # the case's list replaced the base's
    assert merged["meshes"]["spur"]["excitation"]["mean_stiffness"] == 8.0e8  # merged from base


def test_numbers_written_without_a_dot_are_numbers():
    """YAML 1.1 reads 8e8 as a string; the loader turns it into a number where one is due."""
    c = default_config()
    c["meshes"]["spur"]["excitation"]["mean_stiffness"] = "8e8"
    study = prepare_study(copy.deepcopy(c), DEFAULT_CONFIG_PATH.parent)
    assert study.case("optimal").config["meshes"]["spur"]["excitation"]["mean_stiffness"] == 8e8


def test_full_bearing_matrix_is_accepted_and_equals_its_terms():
    """A bearing given as a full 6×6 ``matrix`` passes the checks (no schema default may add
    terms beside it) and builds the same drive-train stiffness as the terms it spells out."""
    import numpy as np

    from pipeline.fem.bearing import bearing_matrix
    from pipeline.study.train import build_drive_train
    from pipeline.study.train_spec import train_spec

    c = default_config()
    terms = c["bearings"]["B1"]["stiffness"]
    c_matrix = copy.deepcopy(c)
    c_matrix["bearings"]["B1"]["stiffness"] = {
        "matrix": bearing_matrix(radial=terms["radial"], tilt=terms["tilt"]).tolist()}
    base = DEFAULT_CONFIG_PATH.parent
    k_terms, k_matrix = (
        [b.stiffness for b in build_drive_train(
            train_spec(prepare_study(raw, base).case("optimal").config, "optimal"),
            {"spur": 8e8, "bevel": 4e8}).model.bearings]
        for raw in (c, c_matrix))
    for a, b in zip(k_terms, k_matrix, strict=True):
        np.testing.assert_allclose(b, a, rtol=1e-12, atol=1e-9)


@pytest.mark.workflow
def test_numbers_without_a_dot_pass_through_snakemake(tmp_path):
    """The same through the command line (a dry run): Snakemake's own reading of the file must
    not refuse ``2.06e11`` (YAML 1.1 gives a string) before the study's loader converts it."""
    c = default_config()
    first = next(iter(c["materials"]))
    c["materials"][first]["youngs_modulus"] = "2.06e11"
    write_yaml(c, tmp_path / "study.yaml")
    result = run_snakemake(["--configfile", "study.yaml", "-n"], cwd=tmp_path, check=False)
    assert result.returncode == 0, result.stderr[-2000:]


def test_bevel_axes_within_the_apex_tolerance_build_a_model():
    """One tolerance for 'the bevel axes intersect' (``fem.builder.APEX_TOLERANCE``): axes
    that miss by half of it pass the configuration check *and* build the drive train (the
    model used to refuse, with a plain ValueError, what the check had accepted)."""
    from pipeline.fem.builder import APEX_TOLERANCE
    from pipeline.study.train import build_drive_train
    from pipeline.study.train_spec import train_spec

    c = default_config()
    c["shafts"]["output"]["origin"][1] += 0.5 * APEX_TOLERANCE
    study = prepare_study(c, DEFAULT_CONFIG_PATH.parent)
    built = build_drive_train(train_spec(study.case("optimal").config, "optimal"),
                              {"spur": 8e8, "bevel": 4e8})
    assert [m.name for m in built.model.meshes] == ["spur", "bevel"]
