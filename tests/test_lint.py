"""Portable execution: ``snakemake --lint`` is clean, and every rule's command runs under
``--software-deployment-method conda`` as well as in the installed environment.

Conda is not installed on the test machines: the conda checks use a stand-in ``conda``
executable that answers only the three questions Snakemake asks before a dry run (``conda info
--json``, ``conda --version``, ``conda config --get channel_priority``), so that Snakemake plans
the jobs exactly as it would with conda and prints their commands; creating or activating the
environment itself is not tested here.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from pipeline import workflow as wf
from pipeline.io import read_dataset

from support import REPO, run_snakemake, small_study, write_yaml

pytestmark = pytest.mark.workflow

RULES = ("ste", "stiffness", "ste_figure", "model", "model_figure", "basis", "modes",
         "response", "spectra", "findings", "report")

CONDA_STAND_IN = """#!/bin/sh
# Stand-in for conda: answers only what Snakemake asks before a dry run.
case "$1" in
  info) echo '{{"conda_prefix": "{prefix}", "platform": "linux-64"}}' ;;
  --version) echo "conda 24.7.1" ;;
  config) echo '{{"get": {{"channel_priority": "strict"}}}}' ;;
  *) echo "conda stand-in: $*" >&2; exit 1 ;;
esac
"""


def _commands(stdout: str) -> dict[str, list[str]]:
    """Shell commands of a ``-n -p`` dry run, by rule (``rule NAME:`` opens each job)."""
    commands: dict[str, list[str]] = {}
    rule = None
    for line in stdout.splitlines():
        if match := re.match(r"(?:local)?rule (\w+):", line):
            rule = match.group(1)
        elif line.startswith("Shell command: ") and line != "Shell command: None":
            commands.setdefault(rule, []).append(line.removeprefix("Shell command: "))
    return commands


@pytest.fixture(scope="module")
def dry_runs(tmp_path_factory) -> tuple[Path, dict[str, list[str]], dict[str, list[str]]]:
    """(folder, commands in the installed environment, commands under conda) of the small
    study."""
    folder = tmp_path_factory.mktemp("deployment")
    write_yaml(small_study(folder), folder / "study.yaml")
    args = ["--configfile", "study.yaml", "-n", "-p"]
    installed = _commands(run_snakemake(args, cwd=folder).stdout)
    bin_dir = folder / "bin"
    bin_dir.mkdir()
    stand_in = bin_dir / "conda"
    stand_in.write_text(CONDA_STAND_IN.format(prefix=folder / "conda"), encoding="utf-8")
    stand_in.chmod(0o755)
    env = {"PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}"}
    conda = _commands(run_snakemake([*args, "--software-deployment-method", "conda"],
                                    cwd=folder, env=env).stdout)
    return folder, installed, conda


def test_lint_reports_nothing(tmp_path):
    """Snakemake's own linter on the workflow with the default study (nothing is run): exit
    status 0 and no lint printed (rules without a software environment, path compositions
    with '+', ...)."""
    result = run_snakemake(["--lint", "--config", "default_study=true"], cwd=tmp_path,
                           check=False)
    output = result.stdout + result.stderr
    assert result.returncode == 0, output
    assert "Lints for" not in output, output
    assert "Congratulations" in output


def test_every_rule_names_the_pipeline_environment():
    """Invariant of the rule files: one ``conda: "../envs/pipeline.yaml"`` per rule, and that
    environment file exists."""
    for path in sorted((REPO / "rules").glob("*.smk")):
        text = path.read_text(encoding="utf-8")
        rules = re.findall(r"^rule \w+:", text, flags=re.M)
        envs = re.findall(r'^    conda:\n        "\.\./envs/pipeline\.yaml"$', text, flags=re.M)
        assert len(envs) == len(rules) > 0, path
    assert (REPO / "envs" / "pipeline.yaml").is_file()


def test_interpreter_under_both_deployment_methods():
    """Closed form: the installed environment's full interpreter path; under conda a bare
    ``python`` with the workflow folder as PYTHONPATH; braces doubled for Snakemake."""
    assert wf.interpreter(False, "/any") == shlex.quote(sys.executable)
    assert wf.interpreter(True, "/work/flow") == "PYTHONPATH=/work/flow python"
    assert wf.interpreter(True, "/a b/{x}") == "PYTHONPATH='/a b/{{x}}' python"


def test_dry_run_commands_start_with_the_deployment_interpreter(dry_runs):
    """Every planned job of every rule, under both methods: the same command after the
    interpreter, which is ``sys.executable`` in the installed environment and the conda
    environment's ``python`` (workflow folder on PYTHONPATH) under conda."""
    _, installed, conda = dry_runs
    assert set(installed) == set(conda) == set(RULES)
    local = f"{shlex.quote(sys.executable)} -m pipeline.stages."
    isolated = f"PYTHONPATH={shlex.quote(str(REPO))} python -m pipeline.stages."
    for rule in RULES:
        assert len(installed[rule]) == len(conda[rule]) > 0, rule
        for a, b in zip(sorted(installed[rule]), sorted(conda[rule]), strict=True):
            assert a.startswith(local) and b.startswith(isolated), (a, b)
            assert a.removeprefix(local) == b.removeprefix(isolated)


def test_conda_command_runs_with_the_environment_python(dry_runs, tmp_path):
    """Second method: the conda form of one ste job, run with a bare ``python`` that is only
    the environment's interpreter (as in an activated conda environment) and PYTHONPATH from
    the command alone, writes the same file (every variable equal, exactly) as the installed
    form of the same job."""
    folder, installed, conda = dry_runs
    [local] = [c for c in installed["ste"] if "results/optimal/ste/spur/T500.nc" in c]
    [isolated] = [c for c in conda["ste"] if "results/optimal/ste/spur/T500.nc" in c]
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "python").symlink_to(sys.executable)
    conda_env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    conda_env["PATH"] = f"{bin_dir}{os.pathsep}{conda_env['PATH']}"
    files = {}
    for name, command, env in (("installed", local, dict(os.environ)),
                               ("conda", isolated, conda_env)):
        work = tmp_path / name
        (work / "results/optimal/ste/spur").mkdir(parents=True)
        (work / "results/optimal/logs/ste/spur").mkdir(parents=True)
        result = subprocess.run(["bash", "-c", command], cwd=work, env=env,
                                capture_output=True, text=True)
        log = (work / "results/optimal/logs/ste/spur/T500.log").read_text()
        assert result.returncode == 0, result.stderr + log
        files[name] = read_dataset(work / "results/optimal/ste/spur/T500.nc")
    assert files["installed"].identical(files["conda"])
