"""What the report shows (pipeline.stages.report_view.select_view): defaults from the findings,
listed speeds and torques, cases and reference case, and a note of every substitution.

Kind: exact checks of a pure selection on the default study's summary (no result file): the
speeds compared are the study's computed speeds (20 rpm steps), so equality is exact.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from pipeline.config.load import DEFAULT_CONFIG_PATH
from pipeline.stages.report_view import SpectraPoint, Worst, select_view, worst_findings
from pipeline.study.cases import prepare_study
from pipeline.workflow import report_study

from support import default_config


def _cases(**report) -> list[dict]:
    """The report's study summary of the default study with ``report`` keys set."""
    cfg = default_config()
    cfg["report"].update(report)
    return json.loads(report_study(prepare_study(cfg, DEFAULT_CONFIG_PATH.parent)))["cases"]


def _findings(rows: list[tuple]) -> xr.Dataset:
    """A findings dataset of (case, torque, speed, block) rows, worst first."""
    n = len(rows)
    columns = list(zip(*rows, strict=True))
    return xr.Dataset({
        "finding_case": ("finding", np.array(columns[0])),
        "finding_torque": ("finding", np.array(columns[1], float)),
        "finding_speed": ("finding", np.array(columns[2], float)),
        "finding_block": ("finding", np.array(columns[3])),
        "finding_bearing": ("finding", np.array(["B5"] * n)),
        "finding_component": ("finding", np.array(["Fz"] * n)),
        "finding_order_label": ("finding", np.array(["1fe2"] * n)),
        "finding_level_db": ("finding", np.linspace(60.0, 50.0, n))})


WORST = worst_findings(_findings([("realistic", 750.0, 4520.0, "approach"),
                                  ("optimal", 500.0, 6100.0, "nominal"),
                                  ("realistic", 955.0, 6000.0, "nominal")]))


def test_worst_findings_reads_the_rows_in_order():
    assert WORST[0] == Worst(case="realistic", torque=750.0, speed_rpm=4520.0, block="approach",
                             what="bearing B5 Fz 1fe2, 60.0 dB")
    assert [w.case for w in WORST] == ["realistic", "optimal", "realistic"]


def test_defaults_are_each_cases_worst_finding_and_every_bearing():
    """Default speed and torque: the case's own worst finding; a case with none takes the
    study's worst (noted); every torque mapped, every bearing shown."""
    view = select_view(_cases(), WORST)
    assert [c.name for c in view.cases] == ["designed", "optimal", "realistic"]
    assert view.case("realistic").points == (SpectraPoint("750", "approach", 4520.0),)
    assert view.case("optimal").points == (SpectraPoint("500", "nominal", 6100.0),)
    assert view.case("designed").points == (SpectraPoint("750", "approach", 4520.0),)
    assert any(n.startswith("case designed: none of its lines") for n in view.notes)
    assert not any("nearest" in n for n in view.notes)  # finding speeds are computed speeds
    for case in view.cases:
        assert case.map_torques == ("500", "750", "955")
        assert case.bearings == tuple(f"B{i}" for i in range(1, 9))
        assert case.components == ("Fx", "Fy", "Fz")
    assert view.reference_case == "designed"


def test_listed_speeds_take_the_nearest_computed_speed_and_say_so():
    """4011 rpm lies between the computed 4000 and 4020 rpm of block approach: 4020 is shown
    (|4011 − 4020| < |4011 − 4000|), noted; 6000 rpm is computed, shown without a note."""
    view = select_view(_cases(speeds_rpm=[4011.0, 6000.0], torques=[955.0, 500.0]), WORST)
    case = view.case("optimal")
    assert case.points == (SpectraPoint("955", "approach", 4020.0),
                           SpectraPoint("500", "approach", 4020.0),
                           SpectraPoint("955", "nominal", 6000.0),
                           SpectraPoint("500", "nominal", 6000.0))
    assert case.map_torques == ("955", "500") and case.point_torques == ("955", "500")
    assert ("case optimal: report.speeds_rpm 4011 rpm is not a computed speed; shown at the "
            "nearest computed speed 4020 rpm (block approach)") in view.notes
    assert not any("6000" in n for n in view.notes)
    assert not any("none of its lines" in n for n in view.notes)  # nothing from the findings


def test_cases_reference_and_comparison():
    """Cases in the listed order; the comparison overlays the reference case first at its
    points, the others at the same torque and their nearest computed speed."""
    view = select_view(_cases(cases=["realistic", "optimal"], reference_case="optimal",
                              bearings=["B5", "B1"], components=["Fz"]), WORST)
    assert [c.name for c in view.cases] == ["realistic", "optimal"]
    assert view.reference_case == "optimal"
    (comparison,) = view.comparisons
    assert comparison.points == (("optimal", SpectraPoint("500", "nominal", 6100.0)),
                                 ("realistic", SpectraPoint("500", "nominal", 6100.0)))
    assert comparison.reference == SpectraPoint("500", "nominal", 6100.0)
    assert view.comparison_bearings == ("B5", "B1") and view.comparison_components == ("Fz",)
    single = select_view(_cases(cases=["optimal"]), WORST)
    assert single.comparisons == () and single.comparison_bearings == ()


def test_a_missing_torque_is_substituted_by_the_nearest():
    """A case without the worst finding's torque shows its nearest torque (|750 − 955| <
    |750 − 500|), noted; so does a compared case without the reference's torque."""
    cases = _cases()
    for case in cases:
        if case["name"] == "designed":
            case["torques"] = ["500", "955"]
    view = select_view(cases, WORST)
    assert view.case("designed").points == (SpectraPoint("955", "approach", 4520.0),)
    assert ("case designed: the worst finding's torque 750 N·m is not computed; shown at the "
            "nearest torque 955 N·m") in view.notes
    cases = _cases()
    for case in cases:
        if case["name"] == "optimal":
            case["torques"] = ["500", "750"]
    view = select_view(cases, worst_findings(_findings([("designed", 955.0, 6000.0,
                                                         "nominal")])))
    assert view.comparisons[0].reference == SpectraPoint("955", "nominal", 6000.0)
    assert dict(view.comparisons[0].points)["optimal"] == SpectraPoint("750", "nominal", 6000.0)
    assert "comparison: case optimal has no torque 955 N·m; compared at 750 N·m" in view.notes
    assert view.case("optimal").points == (SpectraPoint("750", "nominal", 6000.0),)


def test_without_findings_the_middle_of_the_last_block_at_the_top_torque():
    """No finding: today's pick (the middle speed of the last block, 6000 rpm of 5700–6300,
    at the top torque), noted."""
    view = select_view(_cases(), ())
    for case in view.cases:
        assert case.points == (SpectraPoint("955", "nominal", 6000.0),)
    assert view.notes[0].startswith("no finding")


def test_unknown_case_is_refused_by_the_view():
    with pytest.raises(KeyError):
        select_view(_cases(), WORST).case("ideal")
