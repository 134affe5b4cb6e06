"""The corpus of bad inputs (``tests/bad_inputs``, format in ``tests/corpus.py``): each entry is
refused with a :class:`~pipeline.config.errors.ConfigError` naming the key path, the value and
the reason (or accepted with a named warning), in process and through Snakemake's command line
(non-zero exit, the message on standard error, no ``results/`` folder).

Kind of check: behaviour against the expected message of each entry (exact key path, reason
text contained).
"""

from __future__ import annotations

import pytest
from corpus import apply_entry, load_corpus, run_through_snakemake

from pipeline.config.errors import ConfigError
from pipeline.study.cases import prepare_study

CORPUS = load_corpus()
IDS = [case.name for case in CORPUS]


def _matches(path: str, message: str, case) -> bool:
    """The key path is the entry's; the message (reason, or for a study file that cannot be
    read the whole message with its line and column) holds every text of the entry."""
    return path == case.path and all(text in message for text in case.reasons)


def _names_the_place(message: str, case) -> bool:
    """The message names the key (``'PATH'``) or, for a file that cannot be read as YAML
    (path ``<file>``/``<root>``), the study file."""
    if case.path.startswith("<"):
        return "study.yaml" in message
    return f"'{case.path}'" in message


def _load(study_file):
    """The study file through the project's own reader (as the Snakefile reads it)."""
    from pipeline.config.load import load_yaml

    return load_yaml(study_file)


def test_corpus_is_large_and_names_are_unique():
    """The issue asks for at least 80 entries, each its own file."""
    assert len(CORPUS) >= 80, len(CORPUS)
    assert len(set(IDS)) == len(IDS)


@pytest.mark.parametrize("case", CORPUS, ids=IDS)
def test_bad_input_in_process(tmp_path, case):
    """The loader and the checks give the entry's message (or its warning)."""
    study_file = apply_entry(case.entry, tmp_path)
    if case.warning:
        study = prepare_study(_load(study_file), tmp_path)
        found = [w for w in study.warnings if _matches(w.path, w.reason, case)]
        assert found, [str(w) for w in study.warnings]
        return
    with pytest.raises(ConfigError) as info:
        prepare_study(_load(study_file), tmp_path)
    assert _matches(info.value.path, str(info.value), case), str(info.value)
    assert _names_the_place(str(info.value), case), str(info.value)


@pytest.fixture(scope="module")
def snakemake_runs(tmp_path_factory):
    """Every entry through Snakemake's command line, in one interpreter (tests/corpus.py)."""
    jobs, folders = [], {}
    for case in CORPUS:
        folder = tmp_path_factory.mktemp(case.name.replace("/", "-"))
        apply_entry(case.entry, folder)
        folders[case.name] = folder
        jobs.append((folder, ["--configfile", "study.yaml", *(["-n"] if case.warning else [])]))
    results = run_through_snakemake(jobs)
    return {case.name: (result, folders[case.name])
            for case, result in zip(CORPUS, results, strict=True)}


@pytest.mark.workflow
@pytest.mark.parametrize("case", CORPUS, ids=IDS)
def test_bad_input_through_snakemake(snakemake_runs, case):
    """Refused: non-zero exit, the one-line message naming the key and the reason, no results.
    Accepted with a warning: the dry run succeeds and prints the warning."""
    result, folder = snakemake_runs[case.name]
    stderr = result["stderr"]
    assert "UNHANDLED" not in stderr and "Traceback" not in stderr, stderr[-3000:]
    if case.warning:
        assert result["code"] == 0, stderr[-3000:]
        assert "warning" in stderr.lower() and f"'{case.path}'" in stderr, stderr[-3000:]
    else:
        assert result["code"] != 0, stderr[-3000:]
        assert "Study configuration error" in stderr, stderr[-3000:]
        assert _names_the_place(stderr, case), stderr[-3000:]
    assert all(text in stderr for text in case.reasons), stderr[-3000:]
    assert not (folder / "results").exists()
