"""Cluster execution with Snakemake's own executors: the profiles under profiles/.

``profiles/local-cluster`` (cluster-generic executor, local submit and status scripts) runs a
small study with every job its own process, working only from files, and must give the same
results as a local run. ``profiles/slurm`` cannot run here (no SLURM): its keys are checked
against the installed Snakemake's command line and its resources and groups against a dry run.
"""

from __future__ import annotations

import filecmp
import importlib.util
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from pipeline import resources
from pipeline import workflow as wf
from pipeline.io import read_dataset
from pipeline.paths import PATTERNS
from pipeline.study.cases import prepare_study

from support import REPO, run_snakemake, small_study, write_yaml

pytestmark = pytest.mark.workflow

PROFILES = sorted((REPO / "profiles").glob("*/config.yaml"))
PLUGINS = {"slurm": "snakemake_executor_plugin_slurm",
           "cluster-generic": "snakemake_executor_plugin_cluster_generic"}


def _needs_plugin(executor: str) -> None:
    if executor in PLUGINS and importlib.util.find_spec(PLUGINS[executor]) is None:
        pytest.skip(f"the {executor} executor plugin is not installed (it is in the test extra)")


def _profile(name: str) -> dict:
    return yaml.safe_load((REPO / "profiles" / name / "config.yaml").read_text())


def tiny_study(folder: Path) -> Path:
    """The small study at one case and one torque (13 jobs): both meshes, every stage."""
    cfg = small_study(folder)
    cfg["cases"] = {"optimal": cfg["cases"]["optimal"]}
    cfg["operating"]["torques"] = [955.0]
    return write_yaml(cfg, folder / "study.yaml")


@pytest.fixture(scope="module")
def cli_options() -> set[str]:
    """Long options of the installed Snakemake, with those of the installed plugins."""
    result = subprocess.run([sys.executable, "-m", "snakemake", "--help"],
                            capture_output=True, text=True, check=True)
    return set(re.findall(r"--([a-z][a-z0-9-]*)", result.stdout))


@pytest.mark.parametrize("path", PROFILES, ids=lambda p: p.parent.name)
def test_profile_keys_are_options_of_the_installed_snakemake(path, cli_options):
    """Invariant: every key of every profile is a long option of ``snakemake --help`` (a
    misspelt or retired key would be an error at the first cluster run)."""
    profile = yaml.safe_load(path.read_text())
    _needs_plugin(profile.get("executor", ""))
    yte = {"__use_yte__", "__definitions__"}  # YTE directives (the default profile's check)
    unknown = sorted(set(profile) - cli_options - yte)
    assert unknown == [], f"{path}: not options of snakemake {unknown}"


def test_every_grouped_or_resourced_rule_exists():
    """The two cluster profiles name their executors; the rule names in their groups and
    set-resources are rules of the workflow, and every group has a group-components entry."""
    assert _profile("slurm")["executor"] == "slurm"
    assert _profile("local-cluster")["executor"] == "cluster-generic"
    rules = set()
    for smk in (REPO / "rules").glob("*.smk"):
        rules |= set(re.findall(r"^rule (\w+):", smk.read_text(), flags=re.M))
    for name in ("slurm", "local-cluster"):
        profile = _profile(name)
        named = set(profile.get("groups", {})) | set(profile.get("set-resources", {}))
        assert named and named <= rules, (name, named - rules)
        assert set(profile["groups"].values()) == set(profile["group-components"])


def test_slurm_profile_plans_resources_and_groups(tmp_path):
    """Dry run with the SLURM profile: each rule's planned runtime is the profile's
    (set-resources, else default-resources); its mem_mb is the rule's own (pipeline/resources.py,
    passed through: the profile sets no mem_mb per rule and no cpus_per_task), known in a dry
    run for the jobs whose inputs exist (the ste jobs) and <TBD> for the others; the ste and
    stiffness jobs are planned in a group job."""
    profile = _profile("slurm")
    _needs_plugin(profile["executor"])
    tiny_study(tmp_path)
    result = run_snakemake(["--configfile", "study.yaml", "--profile", str(REPO / "profiles/slurm"),
                            "-n"], cwd=tmp_path)
    planned: dict[str, set[tuple[str, int]]] = {}
    rule = None
    for line in result.stdout.splitlines():
        if match := re.match(r"\s*(?:local)?rule (\w+):", line):
            rule = match.group(1)
        elif (match := re.search(r"resources: .*\bmem_mb=(\d+|<TBD>),.*\bruntime=(\d+)",
                                 line)) and rule != "all":
            planned.setdefault(rule, set()).add((match.group(1), int(match.group(2))))
    default = profile["default-resources"]
    assert "cpus_per_task" not in default
    assert set(planned) == set(profile["set-resources"]) | {"model", "basis"}
    for name, values in planned.items():
        wanted = {**default, **profile["set-resources"].get(name, {})}
        assert "mem_mb" not in profile["set-resources"].get(name, {}), name
        assert {runtime for _mem, runtime in values} == {wanted["runtime"]}, name
        memory = {mem for mem, _runtime in values}
        if name == "ste":
            assert memory == {str(resources.mem_mb("ste", None, None))}
        else:
            assert memory == {"<TBD>"}, name
    assert "Group job mesh" in result.stdout and "Group job figures" in result.stdout


def _submit(script: str, folder: Path) -> str:
    jobscript = folder / f"job{len(list(folder.glob('job*.sh')))}.sh"
    jobscript.write_text(script, encoding="utf-8")
    submit = REPO / "profiles/local-cluster/submit.sh"
    return subprocess.run([str(submit), str(jobscript)], cwd=folder, capture_output=True,
                          text=True, check=True, timeout=10).stdout.strip()


def _status(job: str, folder: Path) -> str:
    status = REPO / "profiles/local-cluster/status.sh"
    return subprocess.run([str(status), job], cwd=folder, capture_output=True, text=True,
                          check=True).stdout


def _wait(job: str, folder: Path, timeout: float = 20.0) -> str:
    start = time.monotonic()
    while (state := _status(job, folder)) == "running\n" and time.monotonic() - start < timeout:
        time.sleep(0.1)
    return state


def test_local_submit_and_status_scripts(tmp_path):
    """The submit script returns at once with a job id (the job runs in the background); the
    status script prints exactly one of running, success, failed (the exit status of the job
    script; a job killed without one is failed); the cancel script ends a job."""
    start = time.monotonic()
    slow = _submit("sleep 2\n", tmp_path)
    assert time.monotonic() - start < 1.5
    assert _status(slow, tmp_path) == "running\n"
    good = _submit("exit 0\n", tmp_path)
    bad = _submit("echo oops; exit 3\n", tmp_path)
    assert len({slow, good, bad}) == 3
    assert _wait(good, tmp_path) == "success\n"
    assert _wait(bad, tmp_path) == "failed\n"
    assert (tmp_path / ".snakemake/local-cluster" / bad / "out").read_text() == "oops\n"
    assert _wait(slow, tmp_path) == "success\n"
    hung = _submit("sleep 30\n", tmp_path)
    subprocess.run([str(REPO / "profiles/local-cluster/cancel.sh"), hung], cwd=tmp_path,
                   check=True)
    assert _wait(hung, tmp_path) == "failed\n"


def _result_files(folder: Path) -> set[Path]:
    """Result files of a run, relative to its results folder (not the logs, which hold times)."""
    results = folder / "results"
    return {p.relative_to(results) for p in results.rglob("*")
            if p.is_file() and "logs" not in p.relative_to(results).parts}


def test_local_cluster_run_equals_the_local_run(tmp_path):
    """Second method: the tiny study through profiles/local-cluster (each job or group job
    a process of its own, started by submit.sh, that works only from the files of the jobs
    before it) gives the same result files as a local run: every NetCDF file identical as a
    dataset (values, coordinates, attributes; exactly), every other file byte for byte. The
    report (one job, the slowest: test_report.py checks it) is left out to keep the test short."""
    _needs_plugin("cluster-generic")
    runs = {}
    for name in ("local", "cluster"):
        folder = tmp_path / name
        folder.mkdir()
        tiny_study(folder)
        targets = [t for t in wf.all_targets(prepare_study(yaml.safe_load(
            (folder / "study.yaml").read_text()), folder)) if t != PATTERNS["report"]]
        profile = ["--profile", str(REPO / "profiles/local-cluster")] if name == "cluster" else []
        run_snakemake([*targets, "--configfile", "study.yaml", *profile], cwd=folder)
        runs[name] = folder
    jobs = sorted((runs["cluster"] / ".snakemake/local-cluster").iterdir())
    # 13 jobs in 8 submissions: the ste and stiffness jobs and the figures in one each (the
    # findings job included).
    assert len(jobs) == 8
    assert all((job / "exit").read_text() == "0\n" for job in jobs)
    assert len({(job / "pid").read_text() for job in jobs}) == len(jobs)
    local, cluster = _result_files(runs["local"]), _result_files(runs["cluster"])
    assert local == cluster and len(local) > 12
    for rel in sorted(local):
        a, b = runs["local"] / "results" / rel, runs["cluster"] / "results" / rel
        if rel.suffix == ".nc":
            assert read_dataset(a).identical(read_dataset(b)), rel
        else:
            assert filecmp.cmp(a, b, shallow=False), rel
