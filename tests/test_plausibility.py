"""The units of the schema, the unit mistakes and the plausibility ranges (issue #15).

Kinds of check: invariants of the tables against the schema (exact: every number has a unit,
the unit is the one its description states, every rule names schema keys of its unit and lies
within the schema's bounds, the README section is the generated one); closed-form unit
conversions (relative tolerance 1e-12); behaviour of the messages and warnings on small
studies (exact texts). The bad inputs themselves are entries of ``tests/bad_inputs``.
"""

from __future__ import annotations

import math

import pytest

from pipeline import workflow as wf
from pipeline.config.errors import ConfigError, ConfigWarning, nearest
from pipeline.config.load import DEFAULT_CONFIG_PATH, load_schema, schema_node, unit_of
from pipeline.config.schema_doc import README, rows
from pipeline.config.units import MISTAKES, unit_hint
from pipeline.study import plausibility
from pipeline.study.cases import prepare_study
from pipeline.study.plausibility import RANGES, Plausible, check_plausibility

from support import default_config


def _parts(pattern: str) -> list:
    """A rule's pattern as a concrete key path: names ``x`` (``driver`` for the gear of a
    mesh's modifications), list index 0."""
    pattern = pattern.replace("modifications.*", "modifications.driver")
    rule = Plausible(pattern, "", "", (0, 0), (0, 0))
    return [0 if p == "[]" else ("x" if p == "*" else p) for p in rule.parts()]


def test_every_number_of_the_schema_has_its_unit():
    """Invariant: each number or integer key has an ``x-unit`` and its description states it."""
    schema = load_schema()
    missing, differ = [], []
    for path, kind, text, _, _ in rows(schema):
        if "number" not in kind and "integer" not in kind:
            continue
        parts = [0 if p.endswith("[]") else p for p in path.replace("[]", ".[]").split(".")]
        parts = [0 if p == "[]" else ("x" if p == "<name>" else p) for p in parts]
        unit = schema_node(schema, parts)[1]
        if unit is None:
            missing.append(path)
        elif unit != "SI" and not (unit == "1" or unit in text):
            differ.append((path, unit))
    assert missing == [] and differ == []


def test_unit_of_picks_stiffness_or_damping_by_the_path():
    schema = load_schema()
    assert unit_of(schema, ["bearings", "B1", "stiffness", "radial"]) == "N/m"
    assert unit_of(schema, ["bearings", "B1", "damping", "radial"]) == "N·s/m"
    assert unit_of(schema, ["operating", "torques", 0]) == "N·m"
    assert unit_of(schema, ["gears", "g", "no_such_key"]) is None


def test_every_rule_names_schema_keys_of_its_unit_within_the_schema_bounds():
    """Invariant: usual ⊂ possible ⊂ the schema's bounds; the rule's unit is the key's."""
    schema = load_schema()
    for rule in RANGES:
        node = schema_node(schema, _parts(rule.pattern))[0]
        assert unit_of(schema, _parts(rule.pattern)) == rule.unit, rule.pattern
        assert rule.hard[0] <= rule.usual[0] < rule.usual[1] <= rule.hard[1], rule.pattern
        assert rule.hard[0] >= node.get("minimum", -math.inf), rule.pattern
        assert rule.hard[0] >= node.get("exclusiveMinimum", -math.inf), rule.pattern
        assert rule.hard[1] <= node.get("maximum", math.inf), rule.pattern
        assert rule.hard[1] <= node.get("exclusiveMaximum", math.inf), rule.pattern


def test_readme_plausibility_section_is_the_generated_table():
    text = README.read_text(encoding="utf-8")
    assert plausibility.render_readme(text) == text, (
        "rewrite the section with pipeline.study.plausibility.render_readme")
    assert plausibility.table().count("\n") == len(RANGES) + 1


def test_unit_mistake_factors_closed_form():
    """Closed form: 6000 rpm = 628.3 rad/s; 20° = 0.349 rad; 206 GPa; 7.85 g/cm³."""
    factor = {(unit, m.unit): m.factor for unit, ms in MISTAKES.items() for m in ms}
    assert math.isclose(2 * math.pi * 6000 / 60 * factor["rpm", "rad/s"], 6000, rel_tol=1e-12)
    assert math.isclose(math.radians(20) * factor["deg", "rad"], 20, rel_tol=1e-12)
    assert factor["Pa", "GPa"] == 1e9 and factor["kg/m³", "g/cm³"] == 1e3
    assert factor["N/m", "N/mm"] == 1e3 and factor["N·m", "kN·m"] == 1e3
    assert unit_hint(3.5, "m", lambda v: v < 0.1) == "3.5 looks like mm; write 0.0035"
    assert unit_hint(3.5, "m", lambda v: v < 1e-5) == "3.5 looks like µm; write 3.5e-06"
    assert unit_hint(3.5, "m", lambda v: False) == ""
    assert unit_hint(math.nan, "m", lambda v: True) == ""


def test_nearest_names_the_closest_names_or_nothing():
    assert nearest("face_widht", ["face_width", "module"]) == "did you mean 'face_width'?"
    assert nearest("B10", ["B1", "B0", "gear"]) == "did you mean 'B1' or 'B0'?"  # a tie
    assert nearest("spur_pinon", ["spur_pinion", "spur_wheel", "bevel_pinion"]) == (
        "did you mean 'spur_pinion'?")
    assert nearest("zzz", ["face_width", "module"]) == ""
    assert nearest("SPUR", ["spur", "helical"]) == "did you mean 'spur'?"


def test_warning_reads_like_the_error():
    args = ("gears.g.face_width", 1, "unusual", "optimal")
    assert str(ConfigWarning(*args)) == str(ConfigError(*args))
    with pytest.raises(AttributeError):
        ConfigWarning(*args).path = "x"  # frozen


def test_zero_means_none_and_bounds_are_closed():
    """0 is a bearing term not given (no warning); a value on a usual bound warns not."""
    cfg = {"bearings": {"B": {"stiffness": {"radial": 0.0, "axial": 1e6}}}}
    assert check_plausibility(cfg) == ()
    cfg["bearings"]["B"]["stiffness"]["axial"] = 9.9e5
    (warning,) = check_plausibility(cfg, case="c")
    assert (warning.path, warning.case) == ("bearings.B.stiffness.axial", "c")
    with pytest.raises(ConfigError, match="must be a finite number"):
        check_plausibility({"gears": {"g": {"module": math.inf}}})


def test_default_and_large_studies_have_no_warning():
    from pipeline.config.load import load_yaml

    study = prepare_study(default_config(), DEFAULT_CONFIG_PATH.parent)
    assert study.warnings == ()
    large = DEFAULT_CONFIG_PATH.parents[1] / "examples" / "large" / "study.yaml"
    assert prepare_study(load_yaml(large), large.parent).warnings == ()


def test_a_case_warns_only_where_it_differs(tmp_path):
    cfg = default_config()
    cfg["bearings"]["B1"]["stiffness"]["radial"] = 2e5
    cfg["cases"]["optimal"]["bearings"] = {"B2": {"stiffness": {"radial": 3e5}}}
    study = prepare_study(cfg, DEFAULT_CONFIG_PATH.parent)
    found = [(w.path, w.case) for w in study.warnings]
    assert found == [("bearings.B1.stiffness.radial", None),
                     ("bearings.B2.stiffness.radial", "optimal")]


def test_load_study_prints_each_warning(capsys):
    cfg = default_config()
    cfg["operating"]["torques"] = [0.5, 0.75]
    cfg["report"] = {"torques": "all"}
    study = wf.load_study(cfg, DEFAULT_CONFIG_PATH.parent)
    err = capsys.readouterr().err.splitlines()
    assert len(study.warnings) == 2
    assert err == [f"Study configuration warning: {w}" for w in study.warnings]
    assert "'operating.torques[1]' = 0.75: unusual for an input torque" in err[1]


def test_warnings_found_before_an_error_are_printed_with_it(capsys):
    """A warning may be the cause of a later error: load_study prints it before the error."""
    cfg = default_config()
    cfg["bearings"]["B1"]["stiffness"]["radial"] = 2e5
    cfg["gears"]["spur_pinion"]["material"] = "steal"
    with pytest.raises(SystemExit):
        wf.load_study(cfg, DEFAULT_CONFIG_PATH.parent)
    err = [line for line in capsys.readouterr().err.splitlines() if line]
    assert err[0].startswith("Study configuration warning: config key "
                             "'bearings.B1.stiffness.radial'")
    assert err[1].startswith("Study configuration error: config key "
                             "'gears.spur_pinion.material'")
