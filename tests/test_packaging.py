"""Packaging: the conda environment mirrors pyproject.toml; the README's quick start is CI's."""

from __future__ import annotations

import re
import tomllib

import pytest
import yaml

from support import REPO


def _name(requirement: str) -> str:
    return re.split(r"[<>=!~ \[]", requirement.strip(), maxsplit=1)[0].lower()


def _specifier(requirement: str) -> str:
    """The version bounds of a requirement, without spaces (``numpy >= 1.26`` -> ``>=1.26``)."""
    return requirement.strip()[len(_name(requirement)):].replace(" ", "")


ENV_FILES = sorted((REPO / "envs").glob("*.y*ml"))


def test_there_is_an_environment_file():
    assert REPO / "envs" / "pipeline.yaml" in ENV_FILES


@pytest.mark.parametrize("path", ENV_FILES, ids=lambda p: p.name)
def test_conda_environment_lists_the_runtime_dependencies(path):
    """Every env file under envs/ (the rules' ``conda:`` environments): the runtime
    dependencies of pyproject.toml, each with the same version bounds, the same Python, and
    nothing else but pip."""
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    runtime = {_name(r): _specifier(r) for r in project["dependencies"]}
    env = yaml.safe_load(path.read_text())
    specs = [d for d in env["dependencies"] if isinstance(d, str)]
    conda = {_name(d): _specifier(d) for d in specs}
    assert conda.pop("python") == project["requires-python"]
    assert conda.pop("pip", "") == ""
    assert conda == runtime
    assert [d for d in env["dependencies"] if not isinstance(d, str)] == []


def test_quick_start_has_two_commands_and_ci_runs_the_second():
    readme = (REPO / "README.md").read_text()
    section = readme.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    block = section.split("```", 2)[1]
    commands = [line for line in block.splitlines()[1:] if line.strip()
                and not line.lstrip().startswith("#")]
    assert len(commands) == 2
    assert commands[1] in (REPO / ".ci" / "run").read_text()


def test_results_are_git_ignored():
    ignore = (REPO / ".gitignore").read_text().splitlines()
    assert "results/*" in ignore and ".snakemake/" in ignore


def test_config_readme_key_table_is_current():
    """The key table of config/README.md is the one generated from the schema."""
    from pipeline.config import schema_doc

    text = schema_doc.README.read_text(encoding="utf-8")
    assert schema_doc.render(text) == text, "run: python -m pipeline.config.schema_doc"


def test_every_schema_key_has_a_description():
    from pipeline.config import schema_doc

    missing = [row[0] for row in schema_doc.rows() if not row[2]]
    assert missing == []
