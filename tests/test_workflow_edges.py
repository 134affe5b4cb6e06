"""The workflow's own edges (issue #15 item 3): study files that do not exist or do not read,
Snakemake run outside the repository without a study, and rerun reasons that name the keys.

Kind: behaviour checks of the command line (subprocess Snakemake, one run each, ~3 s) and of
the helpers behind it (in-process): each must end in the one line that says what to do, exit
status 1 and nothing planned; exact text where the text is the point.
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import netCDF4
import pytest

from pipeline import workflow as wf
from pipeline.canonical import canonical_json, config_hash
from pipeline.config.errors import ConfigError
from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.study.cases import prepare_study

from support import REPO, run_snakemake, small_study, write_yaml


def _message(result) -> str:
    """The last non-blank line of stderr (where the workflow's one-line message ends)."""
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    return lines[-1] if lines else ""


# ------------------------------------------------------------- through Snakemake (subprocess)


@pytest.mark.workflow
def test_missing_configfile_is_one_line(tmp_path):
    """Snakemake reads --configfile before the Snakefile (a FileNotFoundError traceback): the
    workflow profile checks it first."""
    result = run_snakemake(["-n", "--configfile", "nope.yaml"], cwd=tmp_path, check=False)
    assert result.returncode == 1
    assert "Traceback" not in result.stderr + result.stdout
    assert _message(result) == (f"Study configuration error: nope.yaml: study file not found "
                                f"(in {tmp_path}): give --configfile PATH of an existing study")


@pytest.mark.workflow
def test_yaml_syntax_error_names_line_and_column(tmp_path):
    (tmp_path / "study.yaml").write_text("study:\n  name: x\n  cases: [a,\nb: 1\n",
                                         encoding="utf-8")
    result = run_snakemake(["-n", "--configfile", "study.yaml"], cwd=tmp_path, check=False)
    assert result.returncode == 1
    assert _message(result).startswith("Study configuration error: study.yaml line 5, column 1: "
                                       "YAML syntax: ")
    assert "began on line 3, column 10" in _message(result)
    assert not (tmp_path / "results").exists()


@pytest.mark.workflow
def test_snakefile_reads_the_configfile_strictly_without_the_profile(tmp_path):
    """With ``--workflow-profile none`` the Snakefile's own strict reading refuses what
    Snakemake's reading accepts (a duplicate key: Snakemake keeps the last)."""
    cfg = small_study(tmp_path)
    text = write_yaml(cfg, tmp_path / "study.yaml").read_text(encoding="utf-8")
    assert "\nreport:" in text
    (tmp_path / "study.yaml").write_text(text + "report: {}\n", encoding="utf-8")
    line = text.count("\n") + 1  # the appended line repeats the study's `report`
    result = run_snakemake(["-n", "--configfile", "study.yaml", "--workflow-profile", "none"],
                           cwd=tmp_path, check=False)
    assert result.returncode == 1
    assert _message(result).startswith(f"Study configuration error: {tmp_path / 'study.yaml'} "
                                       f"line {line}, column 1: key 'report' is given twice")


@pytest.mark.workflow
def test_no_study_outside_the_repository_is_refused(tmp_path):
    """``-s path/to/Snakefile`` in another folder without --configfile plans nothing (the
    default study runs there with ``--config default_study=true``:
    tests/test_workflow.py::test_default_study_dry_run_from_any_folder)."""
    result = run_snakemake(["-n"], cwd=tmp_path, check=False)
    assert result.returncode == 1
    assert _message(result) == (
        f"Study configuration error: no study given, and {tmp_path} is not the workflow's "
        f"folder ({REPO}): give --configfile PATH of a study, or add --config "
        "default_study=true to run the default study (config/config.yaml) here")
    assert not (tmp_path / ".snakemake" / "metadata").exists() or not any(
        (tmp_path / ".snakemake" / "metadata").iterdir())


# ---------------------------------------------------------------------- study_config (in-process)


def test_default_study_in_the_workflow_folder():
    """Without --configfile in the repository: the default study, --config values on top."""
    study = wf.study_config([], {"report": {"findings": 3}}, REPO, REPO)
    expected = load_yaml(DEFAULT_CONFIG_PATH)
    assert study["report"]["findings"] == 3
    del study["report"]["findings"]
    expected.setdefault("report", {}).pop("findings", None)
    assert study == expected


def test_default_study_elsewhere_needs_the_opt_in(tmp_path):
    with pytest.raises(wf.NoStudyGiven) as info:
        wf.study_config([], {}, tmp_path, REPO)
    assert isinstance(info.value, ConfigError)
    for opt_in in (True, "true", "True"):
        study = wf.study_config([], {wf.DEFAULT_STUDY_KEY: opt_in}, tmp_path, REPO)
        assert study == load_yaml(DEFAULT_CONFIG_PATH)  # the key itself is not a study key


def test_configfiles_merge_in_order_then_config_values(tmp_path):
    first = write_yaml({"a": {"x": 1, "y": 2}, "b": [1, 2]}, tmp_path / "one.yaml")
    second = write_yaml({"a": {"y": 3}, "b": [4]}, tmp_path / "two.yaml")
    study = wf.study_config([first, second], {"a": {"z": 5}}, tmp_path, REPO)
    assert study == {"a": {"x": 1, "y": 3, "z": 5}, "b": [4]}


def test_ambiguous_boolean_case_name_stops_the_plan(tmp_path):
    """A case named ``no`` would become the case ``False`` under Snakemake's reading."""
    path = tmp_path / "study.yaml"
    path.write_text("study: {name: s}\ncases:\n  no: {}\n", encoding="utf-8")
    with pytest.raises(ConfigError, match=r"line 3, column 3: 'no' is a boolean in YAML 1\.1"):
        wf.study_config([path], {}, tmp_path, REPO)


# ----------------------------------------------------------------- rerun reasons (in-process)


def test_changed_keys_are_dotted_and_sorted():
    """Closed form: every differing leaf once, lists of equal length item by item."""
    old = {"gears": {"wheel": {"face_width": 0.03, "teeth": 40}}, "speeds": [1.0, 2.0, 3.0],
           "torques": [1.0], "gone": 1}
    new = {"gears": {"wheel": {"face_width": 0.035, "teeth": 40}}, "speeds": [1.0, 2.5, 3.0],
           "torques": [1.0, 2.0], "added": "x"}
    changes = wf.changed_keys(old, new)
    assert [key for key, _, _ in changes] == ["added", "gears.wheel.face_width", "gone",
                                              "speeds[1]", "torques"]
    assert wf.changes_text(changes[1:2]) == "gears.wheel.face_width 0.03 → 0.035"
    assert wf.changes_text(changes[:1]) == 'added (none) → "x"'
    assert wf.changes_text([("k", 2e8, 4.5e-7)]) == "k 200000000 → 4.5e-07"
    assert wf.changes_text([("k", 1.0, 1.0 + 2**-52)]) == "k 1.0 → 1.0000000000000002"
    assert wf.changes_text(changes, limit=2).endswith("; and 3 more")
    assert wf.changed_keys(old, old) == []


def test_slice_hash_names_the_changed_keys_of_an_existing_result(tmp_path, monkeypatch,
                                                                 capsys):
    """The ``config`` param is the result file's ``config_hash`` when nothing changed (nothing
    printed); after an edit of a key of the slice it differs and the job's line names the
    key, once."""
    monkeypatch.chdir(tmp_path)
    cfg = small_study(tmp_path)
    study = prepare_study(cfg, tmp_path)
    w = SimpleNamespace(case="optimal", torque="955")
    w.items = lambda: {"case": "optimal", "torque": "955"}.items()
    piece = wf._slice("model", study, w)
    path = Path(wf.PATTERNS["model"].format(case="optimal", torque="955"))
    path.parent.mkdir(parents=True)
    with netCDF4.Dataset(path, "w") as ds:  # the provenance attributes of write_dataset
        ds.config_slice = canonical_json(piece)
        ds.config_hash = config_hash(piece)
    wf._REPORTED.clear()
    assert wf.slice_hash("model", study, w) == config_hash(piece)
    assert capsys.readouterr().err == ""

    cfg["bearings"]["B1"]["stiffness"]["radial"] *= 2
    edited = prepare_study(cfg, tmp_path)
    wf._REPORTED.clear()
    new_hash = wf.slice_hash("model", edited, w)
    err = capsys.readouterr().err
    old = study.case("optimal").config["bearings"]["B1"]["stiffness"]["radial"]
    assert new_hash != config_hash(piece)
    assert err.startswith("model (case optimal, torque 955): config changed: ")
    assert f": bearings.B1.stiffness.radial {old:.12g} → {2 * old:.12g}" in err
    wf.slice_hash("model", edited, w)
    assert capsys.readouterr().err == ""  # once per job

    # Snakemake's record holding the new hash: the file is not compared (nothing printed)
    wf._REPORTED.clear()
    assert wf.slice_hash("model", edited, w, lambda p: [repr(new_hash), "'code'"]) == new_hash
    assert capsys.readouterr().err == ""
    # a record with another hash, or none: the file is compared
    for record in ([repr(config_hash(piece))], None):
        wf._REPORTED.clear()
        wf.slice_hash("model", edited, w, lambda p, r=record: r)
        assert "B1.stiffness.radial" in capsys.readouterr().err


def test_recorded_params_without_persistence_is_none():
    """Before Snakemake has a persistence (or with none), no record: the file decides."""
    assert wf.recorded_params(SimpleNamespace(persistence=None))("results/x.nc") is None
    assert wf.recorded_params(SimpleNamespace())("results/x.nc") is None


def test_slice_argument_is_the_json_and_is_not_recorded():
    """The ``--slice`` text is the canonical JSON; not a builtin type, so Snakemake leaves it
    out of its params record (persistence ``_serialize_param_builtin``)."""
    argument = wf.SliceArgument('{"a":1}')
    assert str(argument) == '{"a":1}' and f"{argument}" == '{"a":1}'
    assert not isinstance(argument, str | int | float | list | tuple | dict)
