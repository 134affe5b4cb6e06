"""The Snakemake workflow end to end on a small study, and incremental recomputation.

Each run goes through the command line from a temporary folder with ``-s`` pointing at the
repository's Snakefile, so results land under the working folder and the study file runs
alone (not merged into the default study).
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from pipeline import registry
from pipeline.canonical import config_hash
from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.io import read_dataset
from pipeline.study.cases import format_torque, prepare_study

from support import run_snakemake, small_study, write_yaml

pytestmark = pytest.mark.workflow


def _after_response(case: str, torques) -> set[str]:
    """What a new response file of ``case`` at ``torques`` brings: its spectra and export,
    the findings and the report."""
    out = {f"results/{case}/spectra/T{t}/nominal.nc" for t in torques}
    out |= {f"results/{case}/export/T{t}/nominal" for t in torques}
    out |= REPORT
    return out


#: the study-wide outputs: the report and the findings (results/report/)
REPORT = {"results/report/index.html", "results/report/findings.nc",
          "results/report/findings.csv", "results/report/findings_bearings.csv"}


def planned(folder: Path, study: str = "study.yaml") -> set[str]:
    """Output files Snakemake would (re)compute, from ``--summary``."""
    result = run_snakemake(["--configfile", study, "--summary"], cwd=folder)
    rows = [line.split("\t") for line in result.stdout.splitlines() if line.startswith("results/")]
    return {row[0] for row in rows if len(row) >= 6 and row[5].strip() != "no update"}


def test_every_result_file_has_units_and_provenance(small_run):
    """Every NetCDF file of the run: every variable and coordinate name registered, with the
    registry's units and long name; provenance attributes whose hash matches the stored config
    slice."""
    files = sorted((small_run / "results").rglob("*.nc"))
    assert files
    for path in files:
        ds = read_dataset(path)
        for name, var in list(ds.data_vars.items()) + list(ds.coords.items()):
            assert var.attrs.get("units"), f"{path}: {name} has no units"
            assert var.attrs.get("long_name"), f"{path}: {name} has no long_name"
            assert name in registry.RESULTS, f"{path}: {name} is not a registered result name"
            entry = registry.RESULTS[name]
            assert var.attrs["units"] == entry.units, (path, name)
            assert var.attrs["long_name"] == entry.long_name, (path, name)
        for key in ("pipeline_version", "config_slice", "config_hash", "code_fingerprint",
                    "stage"):
            assert ds.attrs.get(key), f"{path}: no {key}"
        assert config_hash(json.loads(ds.attrs["config_slice"])) == ds.attrs["config_hash"]


def test_study_runs_alone_with_its_cases_torques_and_meshes(small_run):
    """The study file is not merged into the default: only its torques and cases appear."""
    study = yaml.safe_load((small_run / "study.yaml").read_text())
    expected = {
        f"results/{case}/stiffness/{mesh}/T{format_torque(t)}.nc"
        for case in study["cases"] for mesh in study["meshes"]
        for t in study["operating"]["torques"]
    }
    found = {str(p.relative_to(small_run)) for p in (small_run / "results").rglob("*.nc")
             if "/stiffness/" in str(p)}
    assert found == expected
    models = {str(p.relative_to(small_run)) for p in (small_run / "results").rglob("*.nc")
              if "/model/" in str(p)}
    assert models == {f"results/{case}/model/T{format_torque(t)}.nc"
                      for case in study["cases"] for t in study["operating"]["torques"]}


def test_tabulated_case_uses_the_table(small_run):
    """The table case's bevel stiffness is the table's 1/(r c(θ)), not the synthetic value."""
    ds = read_dataset(small_run / "results/tabulated/stiffness/bevel/T955.nc")
    assert ds.attrs["excitation_method"] == "table"
    k = ds["mesh_stiffness"].values
    radius = float(ds["measuring_radius"])
    phase = ds["pinion_angle"].values * 23
    slope = 1.2e-8 * (1.0 + 0.2 * np.sin(phase))
    np.testing.assert_allclose(k, 1.0 / (radius * slope), rtol=1e-6)


def test_speed_change_reruns_only_the_response(copy_of_run):
    """A new speed in a block reruns that block's response jobs (and, since the block's new
    top speed extends the sweep, the modes stage, whose Campbell range and critical-speed
    window follow the sweep's ends), never ste, stiffness or model."""
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())
    study["operating"]["speeds_rpm"][0]["stop"] = 6200.0
    write_yaml(study, copy_of_run / "study.yaml")
    stages = {path.split("/")[1] if "/report/" in path else path.split("/")[2]
              for path in planned(copy_of_run)}
    assert stages == {"response", "modes", "spectra", "export", "report"}


def test_clocking_edit_reruns_neither_model_nor_modes(copy_of_run):
    """Kind: invariant of the data flow (issue #12 item 1). A mesh clocking angle changes no
    matrix: the modes and response stages read the model from the model file alone, so the
    edit plans the response and what follows it, never ste, stiffness, model or modes."""
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())
    study["meshes"]["spur"]["clocking_deg"] = 3.0
    write_yaml(study, copy_of_run / "study.yaml")
    stages = {path.split("/")[1] if "/report/" in path else path.split("/")[2]
              for path in planned(copy_of_run)}
    assert stages == {"response", "spectra", "export", "report"}


def _stages(paths) -> set[str]:
    return {path.split("/")[1] if "/report/" in path else path.split("/")[2] for path in paths}


def test_modal_ratio_edit_reruns_no_model(copy_of_run):
    """Kind: invariant of the data flow (issue #12). The group damping is the basis stage's:
    editing ``damping.modal_ratio`` plans the basis and everything that reads it, never ste,
    stiffness or model."""
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())
    study["damping"]["modal_ratio"] = 0.03
    write_yaml(study, copy_of_run / "study.yaml")
    assert _stages(planned(copy_of_run)) == {"basis", "modes", "response", "spectra", "export",
                                             "report"}


def test_bearing_stiffness_edit_reruns_from_the_model(copy_of_run):
    """Kind: invariant of the data flow (issue #12). A bearing stiffness changes the model:
    model (and its figure), basis, modes, response and what follows rerun, never ste or
    stiffness."""
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())
    old = study["bearings"]["B1"]["stiffness"]["radial"]
    study["bearings"]["B1"]["stiffness"]["radial"] *= 1.1
    write_yaml(study, copy_of_run / "study.yaml")
    assert _stages(planned(copy_of_run)) == {"model", "basis", "modes", "response", "spectra",
                                             "export", "report"}
    # the dry run names the key once per job (issue #15), and no slice JSON
    result = run_snakemake(["--configfile", "study.yaml", "-n"], cwd=copy_of_run)
    new = study["bearings"]["B1"]["stiffness"]["radial"]
    line = (f"model (case optimal, torque 955): config changed: "
            f"bearings.B1.stiffness.radial "
            f"{old:.12g} → {new:.12g}")
    assert result.stderr.count(line) == 1, result.stderr
    assert '{"' not in result.stdout


def test_added_speed_block_reruns_no_existing_response(copy_of_run):
    """Kind: invariant of the data flow (issue #12). A new speed block within the basis band
    (the sweep's top speed rounded up to 1000 rpm) beyond the sweep's top speed plans its own
    response, spectra and export, the modes (their Campbell range and critical-speed window
    follow the sweep's ends) and the report, but no existing response job and no model or
    basis."""
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())
    study["operating"]["speeds_rpm"].append({"name": "extra", "start": 6150.0, "stop": 6250.0,
                                             "num": 2})
    write_yaml(study, copy_of_run / "study.yaml")
    paths = planned(copy_of_run)
    assert _stages(paths) == {"modes", "response", "spectra", "export", "report"}
    assert all(p.endswith("extra.nc") for p in paths if "/response/" in p)


def test_block_inside_the_sweep_reruns_no_modes(copy_of_run):
    """Kind: invariant of the data flow (issue #13 item 3). The modes stage sees only the
    sweep's lowest and highest speed: a block added inside the sweep plans its own response,
    spectra and export and the report, but no modes, no existing response and nothing
    upstream."""
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())
    block = study["operating"]["speeds_rpm"][0]
    study["operating"]["speeds_rpm"].append({"name": "inner", "start": block["start"] + 10.0,
                                             "stop": block["stop"] - 10.0, "num": 3})
    write_yaml(study, copy_of_run / "study.yaml")
    paths = planned(copy_of_run)
    assert _stages(paths) == {"response", "spectra", "export", "report"}
    assert all(p.endswith("inner.nc") for p in paths if "/response/" in p)


def test_report_only_edit_plans_only_the_report(copy_of_run):
    """Kind: invariant of the data flow (issue #13 item 4, issue #14 item 5). The report keys
    are the report's alone: editing them (the components, and every key that steers what the
    spectra, maps and comparison show) plans the report and nothing else."""
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())
    block = study["operating"]["speeds_rpm"][0]
    study.setdefault("report", {})["components"] = ["Fx", "Fy"]
    write_yaml(study, copy_of_run / "study.yaml")
    assert planned(copy_of_run) == {"results/report/index.html"}
    study["report"].update(speeds_rpm=[float(block["start"])],
                           torques=[float(study["operating"]["torques"][0])],
                           cases=sorted(study["cases"])[::-1],
                           reference_case=sorted(study["cases"])[-1], bearings=["B1"])
    write_yaml(study, copy_of_run / "study.yaml")
    assert planned(copy_of_run) == {"results/report/index.html"}


def test_findings_keys_plan_only_findings_and_report(copy_of_run):
    """Kind: invariant of the data flow (issue #14). ``report.noise_floor`` and
    ``report.findings`` are the findings stage's keys: editing them plans the findings and the
    report (which shows them), nothing else; the other report keys plan the report alone
    (test_report_only_edit_plans_only_the_report)."""
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())
    study.setdefault("report", {})["noise_floor"] = 1e-4
    study["report"]["findings"] = 5
    write_yaml(study, copy_of_run / "study.yaml")
    assert planned(copy_of_run) == REPORT


def test_time_histories_edit_plans_only_spectra_and_report(copy_of_run):
    """Kind: invariant of the data flow (issue #13 item 4). ``spectra.time_histories_rpm``
    changes what the spectra files store: the spectra (and the export they write) and the
    report rerun, never a response or anything before it."""
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())
    block = study["operating"]["speeds_rpm"][0]
    study.setdefault("spectra", {})["time_histories_rpm"] = [float(block["start"])]
    write_yaml(study, copy_of_run / "study.yaml")
    assert _stages(planned(copy_of_run)) == {"spectra", "export", "report"}


def test_adding_a_case_plans_only_that_case(copy_of_run):
    """Kind: invariant of the data flow (issue #13 item 4). A new case plans its own jobs and
    the report (which shows every case), no job of an existing case."""
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())
    study["cases"]["added"] = dict(study["cases"]["optimal"])
    write_yaml(study, copy_of_run / "study.yaml")
    paths = planned(copy_of_run)
    assert REPORT <= paths
    assert paths - REPORT
    assert all(p.startswith("results/added/") for p in paths - REPORT), sorted(paths)


def test_logs_are_written(small_run):
    logs = list((small_run / "results").glob("*/logs/ste/*/*.log"))
    assert logs and "wrote" in logs[0].read_text()


@pytest.fixture()
def copy_of_run(small_run, tmp_path):
    folder = tmp_path / "run"
    shutil.copytree(small_run, folder)
    return folder


def test_nothing_planned_when_nothing_changed(copy_of_run):
    assert planned(copy_of_run) == set()


def test_reordering_keys_plans_nothing(copy_of_run):
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())

    def reverse(obj):
        if isinstance(obj, dict):
            return {k: reverse(obj[k]) for k in reversed(list(obj))}
        if isinstance(obj, list):
            return [reverse(v) for v in obj]
        return obj

    write_yaml(reverse(study), copy_of_run / "study.yaml")
    assert planned(copy_of_run) == set()


def test_changing_one_mesh_harmonics_plans_only_that_mesh(copy_of_run):
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())
    study["cases"]["realistic"]["meshes"]["spur"]["excitation"]["harmonics"][1]["amplitude"] = 0.05
    write_yaml(study, copy_of_run / "study.yaml")
    torques = [format_torque(t) for t in study["operating"]["torques"]]
    expected = {f"results/realistic/{stage}/spur/T{t}.nc" for stage in ("ste", "stiffness")
                for t in torques}
    downstream = {f"results/realistic/{stage}/T{t}.nc" for t in torques
                  for stage in ("model", "basis", "modes")}
    downstream |= {f"results/realistic/modes/T{t}_critical_modes.png" for t in torques}
    downstream |= {f"results/realistic/response/T{t}/nominal.nc" for t in torques}
    downstream |= _after_response("realistic", torques)
    downstream |= {"results/realistic/model/drivetrain.png",
                   "results/realistic/stiffness/spur/ste_stiffness.png"}
    assert planned(copy_of_run) == expected | downstream


def test_adding_a_torque_plans_only_the_new_torque(copy_of_run):
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())
    study["operating"]["torques"].append(700.0)
    write_yaml(study, copy_of_run / "study.yaml")
    expected = {f"results/{case}/{stage}/{mesh}/T700.nc" for case in study["cases"]
                for mesh in study["meshes"] for stage in ("ste", "stiffness")}
    expected |= {f"results/{case}/{stage}/T700.nc" for case in study["cases"]
                 for stage in ("model", "basis", "modes")}
    expected |= {f"results/{case}/modes/T700_critical_modes.png" for case in study["cases"]}
    expected |= {f"results/{case}/response/T700/nominal.nc" for case in study["cases"]}
    for case in study["cases"]:
        expected |= _after_response(case, ["700"])
    expected |= {f"results/{case}/stiffness/{mesh}/ste_stiffness.png" for case in study["cases"]
                 for mesh in study["meshes"]}  # the figures show every torque
    assert planned(copy_of_run) == expected


def test_editing_the_table_file_plans_only_the_tabulated_mesh(copy_of_run):
    from support import linear_table

    linear_table(copy_of_run / "bevel_ste.csv", 23, [800.0, 1600.0, 2400.0], slope_scale=1.1)
    study = yaml.safe_load((copy_of_run / "study.yaml").read_text())
    torques = [format_torque(t) for t in study["operating"]["torques"]]
    expected = {f"results/tabulated/{stage}/bevel/T{t}.nc" for stage in ("ste", "stiffness")
                for t in torques}
    expected |= {f"results/tabulated/{stage}/T{t}.nc" for t in torques
                 for stage in ("model", "basis", "modes")}
    expected |= {f"results/tabulated/modes/T{t}_critical_modes.png" for t in torques}
    expected |= {f"results/tabulated/response/T{t}/nominal.nc" for t in torques}
    expected |= _after_response("tabulated", torques)
    expected |= {"results/tabulated/model/drivetrain.png",
                 "results/tabulated/stiffness/bevel/ste_stiffness.png"}
    assert planned(copy_of_run) == expected


def test_default_study_dry_run_from_any_folder(tmp_path):
    """Without --configfile, from a folder outside the repository, the default study is
    planned with ``--config default_study=true`` (without it: nothing,
    tests/test_workflow_edges.py): one ste and one stiffness job per case, mesh and torque."""
    result = run_snakemake(["-n", "--config", "default_study=true"], cwd=tmp_path)
    default = prepare_study(load_yaml(DEFAULT_CONFIG_PATH),
                                DEFAULT_CONFIG_PATH.parent)
    count = sum(len(c.meshes) * len(c.torques) for c in default.cases.values())
    stats = dict(line.split()[:2] for line in result.stdout.splitlines()
                 if line.split()[:1] in (["ste"], ["stiffness"]) and len(line.split()) == 2)
    assert stats == {"ste": str(count), "stiffness": str(count)}
    models = sum(len(c.torques) for c in default.cases.values())
    for stage in ("model", "basis", "modes"):
        assert any(line.split() == [stage, str(models)] for line in result.stdout.splitlines())
    responses = sum(len(c.torques) * len(c.speed_blocks) for c in default.cases.values())
    for stage in ("response", "spectra"):
        assert any(line.split() == [stage, str(responses)]
                   for line in result.stdout.splitlines())
    assert any(line.split() == ["report", "1"] for line in result.stdout.splitlines())
    assert not (tmp_path / "results").exists()


def test_small_study_fixture_is_valid(tmp_path):
    prepare_study(small_study(tmp_path), tmp_path)
