"""Bad study configurations: a clear error naming the key, the value and the reason, raised
before any job runs and leaving no result file (checked through the Snakemake command line)."""

from __future__ import annotations

import copy

import pytest

from pipeline.config.errors import ConfigError
from pipeline.config.load import BASE_CASE, DEFAULT_CONFIG_PATH
from pipeline.study.cases import prepare_study

from support import default_config, linear_table, run_snakemake, write_yaml


def _set(path: str, value):
    def mutate(c):
        target = c
        keys = path.split(".")
        for key in keys[:-1]:
            target = target[int(key)] if isinstance(target, list) else target[key]
        last = keys[-1]
        if isinstance(target, list):
            target[int(last)] = value
        else:
            target[last] = value
    return mutate


def _shift(path: str, index: int, delta: float):
    def mutate(c):
        target = c
        for key in path.split("."):
            target = target[key]
        target[index] += delta
    return mutate


def _station(gear: str, delta: float):
    def mutate(c):
        c["gears"][gear]["station"] += delta
    return mutate


def _table(levels, torques=None):
    def mutate(c, folder):
        linear_table(folder / "t.csv", 23, levels)
        c["meshes"]["bevel"]["excitation"] = {"method": "table", "file": "t.csv"}
        for case in c["cases"].values():
            case["meshes"].pop("bevel", None)
        if torques is not None:
            c["operating"]["torques"] = torques
    return mutate


def _bad_name(c):
    c["meshes"]["bad/name"] = c["meshes"].pop("spur")


def _duplicate_block(c):
    c["operating"]["speeds_rpm"][1]["name"] = c["operating"]["speeds_rpm"][0]["name"]


def _swap_bevel(c):
    mesh = c["meshes"]["bevel"]
    mesh["driver"], mesh["driven"] = mesh["driven"], mesh["driver"]


def _case_unknown_key(c):
    c["cases"]["optimal"]["meshes"]["spur"]["excitation"]["amplitude"] = 0.1


def _high_order(c):
    c["ste"]["points_per_period"] = 8
    c["cases"]["realistic"]["meshes"]["spur"]["excitation"]["harmonics"].append(
        {"order": 5, "amplitude": 0.01})


def _big_harmonics(c):
    c["cases"]["realistic"]["meshes"]["bevel"]["excitation"]["harmonics"][0]["amplitude"] = 0.9


def _asymmetric_bearing(c):
    matrix = [[0.0] * 6 for _ in range(6)]
    for i in range(6):
        matrix[i][i] = 1e8
    matrix[0][1] = 1e6
    c["bearings"]["B1"]["stiffness"] = {"matrix": matrix}


def _case_reference(c):
    c["cases"]["optimal"]["report"] = {"reference_case": "optimal"}


BAD = [
    ("unknown-top-key", _set("meshs", {}), "<root>", "unknown key(s) ['meshs']"),
    ("negative-stiffness", _set("meshes.spur.excitation.mean_stiffness", -1.0),
     "meshes.spur.excitation.mean_stiffness", "must be > 0"),
    ("unknown-gear", _set("meshes.spur.driver", "nope"), "meshes.spur.driver",
     "no gear of that name"),
    ("station-off-shaft", _set("bearings.B1.station", 5.0), "bearings.B1.station",
     "station is off shaft 'input'"),
    ("centre-distance", _shift("shafts.intermediate.origin", 1, 0.002),
     "gears.spur_wheel.station", "centre distance"),
    ("module-mismatch", _set("gears.spur_wheel.module", 0.004), "gears.spur_wheel.module",
     "differs from its mate"),
    ("bevel-axes-miss", _shift("shafts.output.origin", 1, 0.01), "shafts.output.origin",
     "miss each other"),
    ("bevel-node", _station("bevel_wheel", 0.01), "gears.bevel_wheel.station",
     "from the pitch apex"),
    ("bevel-face-widths", _set("gears.bevel_wheel.face_width", 0.030),
     "gears.bevel_wheel.face_width", "same face width"),
    ("table-one-level", _table([800.0]), "meshes.bevel.excitation.file",
     "at least two torque levels"),
    ("table-range", _table([800.0, 1600.0]), "operating.torques", "outside the table range"),
    ("harmonics-sum", _big_harmonics, "meshes.bevel.excitation.harmonics", "sum to"),
    ("speed-order", _set("operating.speeds_rpm.0.stop", 1000.0), "operating.speeds_rpm[0].stop",
     "must not be below start"),
    ("duplicate-block", _duplicate_block, "operating.speeds_rpm[1].name", "must be unique"),
    ("bore-too-big", _set("shafts.input.sections.1.inner_diameter", 0.06),
     "shafts.input.sections[1].inner_diameter", "must be smaller than outer_diameter"),
    ("zero-axis", _set("shafts.input.axis", [0.0, 0.0, 0.0]), "shafts.input.axis",
     "zero vector"),
    ("bad-name", _bad_name, "meshes", "must be a name"),
    ("points-per-period", _high_order, "ste.points_per_period", "too few for harmonic order 5"),
    ("asymmetric-bearing", _asymmetric_bearing, "bearings.B1.stiffness.matrix",
     "must be symmetric"),
    ("negative-torque", _set("operating.torques", [-100.0]), "operating.torques[0]",
     "must be > 0"),
    ("reversed-power-flow", _swap_bevel, "meshes.bevel.driver", "not driven from the input"),
    ("case-unknown-key", _case_unknown_key, "meshes.spur.excitation",
     "do not belong to method 'synthetic'"),
    ("spur-helix", _set("gears.spur_pinion.helix_angle_deg", 10.0),
     "gears.spur_pinion.helix_angle_deg", "no helix angle"),
    ("teeth-text", _set("gears.spur_pinion.teeth", "many"), "gears.spur_pinion.teeth",
     "must be of type integer"),
    ("relief-too-large", _set("cases.designed.meshes.spur.excitation.modifications.driver."
                              "tip_relief", 5e-3), "meshes.spur.excitation.modifications",
     "tip_relief"),
    ("pointed-tooth", _set("gears.spur_pinion.addendum_coefficient", 1.9), "gears.spur_pinion",
     "mesh 'spur'"),
    ("axially-free-shaft", _set("bearings.B7.stiffness.axial", 0.0), "bearings",
     "zero-energy mode"),
    ("report-unknown-bearing", _set("report.bearings", ["B1", "B9"]), "report.bearings[1]",
     "no bearing of that name"),
    ("report-unknown-case", _set("report.cases", ["optimal", "nominal"]), "report.cases[1]",
     "no case of that name"),
    ("report-case-twice", _set("report.cases", ["optimal", "optimal"]), "report.cases[1]",
     "listed twice"),
    ("report-reference-not-shown", lambda c: c["report"].update(
        cases=["optimal", "realistic"], reference_case="designed"), "report.reference_case",
     "not among report.cases"),
    ("report-reference-unknown", _set("report.reference_case", "ideal"),
     "report.reference_case", "no case of that name"),
    ("report-reference-in-a-case", _case_reference, "report.reference_case",
     "a study-wide key"),
    ("report-speed-outside", _set("report.speeds_rpm", [6000.0, 3000.0]),
     "report.speeds_rpm[1]", "outside every speed block of the case (4000–5680, 5700–6300 rpm)"),
    ("report-torque-not-computed", _set("report.torques", [955.0, 600.0]), "report.torques[1]",
     "not an input torque of the case"),
    ("report-speeds-word", _set("report.speeds_rpm", "all"), "report.speeds_rpm",
     "must be one of ['worst']"),
]


def _bad_study(mutate, folder):
    c = default_config()
    if mutate.__code__.co_argcount == 2:
        mutate(c, folder)
    else:
        mutate(c)
    return c


@pytest.mark.parametrize(("mutate", "path", "reason"), [b[1:] for b in BAD],
                         ids=[b[0] for b in BAD])
def test_bad_config_is_refused_in_process(tmp_path, mutate, path, reason):
    """The library raises ConfigError with the key path and the reason."""
    study = _bad_study(mutate, tmp_path)
    with pytest.raises(ConfigError) as info:
        prepare_study(study, tmp_path)
    assert info.value.path == path, str(info.value)
    assert reason in info.value.reason, str(info.value)
    assert f"'{path}'" in str(info.value)


@pytest.mark.workflow
@pytest.mark.parametrize(("mutate", "path", "reason"), [b[1:] for b in BAD],
                         ids=[b[0] for b in BAD])
def test_bad_config_stops_snakemake_before_any_job(tmp_path, mutate, path, reason):
    """Through Snakemake: non-zero exit, the message on stderr, no results/ folder."""
    write_yaml(_bad_study(mutate, tmp_path), tmp_path / "study.yaml")
    result = run_snakemake(["--configfile", "study.yaml"], cwd=tmp_path, check=False)
    assert result.returncode != 0
    assert "Study configuration error" in result.stderr
    assert f"'{path}'" in result.stderr and reason in result.stderr
    assert not (tmp_path / "results").exists()


def test_default_study_is_valid():
    """The default study passes every check and has the paper's two cases."""
    study = prepare_study(default_config(), DEFAULT_CONFIG_PATH.parent)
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
