"""Interrupted, concurrent and repeated runs of the workflow (issue #15, items 4 and 6).

One module-scoped fixture runs a one-case, one-torque study (11 jobs) in two folders:

- run A: uninterrupted, ``--cores 1``; while it runs, a second Snakemake is started in the same
  folder (it must be refused by Snakemake's lock);
- run B: ``--cores 2``, killed with SIGKILL (its whole process group) as soon as a response
  job has started, then resumed the way README ("Interrupted runs") documents:
  ``snakemake --unlock`` and ``snakemake --rerun-incomplete`` with the same options.

The checks compare B with A: every NetCDF file identical (values, coordinates, attributes:
``xarray.testing.assert_identical``, exact), every other result file byte-equal, and the
resume ran only the jobs that had not finished before the kill. The report stage (5 min on a
shared 2-core machine, tests/test_report.py checks it) is left out with ``--omit-from report``.
"""

from __future__ import annotations

import base64
import os
import re
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import xarray as xr

from pipeline.io import read_dataset, write_dataset
from pipeline.registry import RESULTS

from support import SNAKEFILE, run_snakemake, small_study, write_yaml

#: options of every run of the module (the report stage left out: see the module docstring)
OPTIONS = ["--configfile", "study.yaml", "--omit-from", "report"]
#: Snakemake's message when the folder is locked by another run (or by a killed one)
LOCKED = "Directory cannot be locked"
#: Snakemake's message when outputs of killed jobs are marked incomplete
INCOMPLETE = "--rerun-incomplete"


def tiny_study(folder: Path) -> dict:
    """:func:`support.small_study` cut to one case and one torque (three speeds)."""
    cfg = small_study(folder)
    cfg["cases"] = {"optimal": cfg["cases"]["optimal"]}
    cfg["operating"]["torques"] = [955.0]
    return cfg


def _start(folder: Path, cores: int) -> subprocess.Popen:
    """Snakemake in its own process group (so that the test can kill every job with it)."""
    command = [sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), "--cores", str(cores),
               *OPTIONS]
    return subprocess.Popen(command, cwd=folder, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)


def _wait_for(condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.02)


def _children_cpu() -> float:
    """User and system CPU time [s] of the waited-for child processes (theirs included)."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _files(folder: Path) -> dict[str, os.stat_result]:
    """Every file under ``results/`` (relative path → stat), logs excepted (timestamped)."""
    root = folder / "results"
    return {str(p.relative_to(folder)): p.stat() for p in sorted(root.rglob("*"))
            if p.is_file() and "logs" not in p.relative_to(root).parts}


def _incomplete(folder: Path) -> set[str]:
    """Outputs Snakemake had marked incomplete (started, not registered as finished):
    ``.snakemake/incomplete/`` holds one marker per output, named by its base64 path."""
    markers = folder / ".snakemake" / "incomplete"
    if not markers.is_dir():
        return set()
    # a long name is cut into folders whose names start with "@" (snakemake.persistence.file)
    names = ("".join(part.lstrip("@") for part in m.relative_to(markers).parts)
             for m in markers.rglob("*") if m.is_file())
    return {base64.urlsafe_b64decode(name.encode()).decode() for name in names}


def _jobs(log: str) -> int:
    """Number of jobs a Snakemake log started (``rule NAME:`` headers; the target rule
    ``all`` is not a job that computes anything)."""
    return sum(1 for line in log.splitlines()
               if re.fullmatch(r"(local)?rule \w+:", line.strip()) and "rule all:" not in line)


def _job_outputs(log: str) -> list[str]:
    """The output files of every job a Snakemake log started (``output: a, b`` lines)."""
    return [name.strip() for line in log.splitlines() if line.strip().startswith("output: ")
            for name in line.strip()[len("output: "):].split(",")]


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict:
    """Runs A and B (see the module docstring) with their outputs, timings and snapshots."""
    out: dict = {}
    folders = {}
    for name in ("a", "b"):
        folders[name] = tmp_path_factory.mktemp(f"run_{name}")
        write_yaml(tiny_study(folders[name]), folders[name] / "study.yaml")
    a, b = folders["a"], folders["b"]

    # run A, uninterrupted, with a second Snakemake started in its folder while it runs
    cpu = _children_cpu()
    start = time.monotonic()
    first = _start(a, cores=1)
    locks = a / ".snakemake" / "locks"
    _wait_for(lambda: locks.is_dir() and any(locks.iterdir()), 120, "run A's lock")
    out["second"] = run_snakemake(OPTIONS, cwd=a, check=False)
    out["second_ended_before_first"] = first.poll() is None
    log_a, _ = first.communicate(timeout=600)
    assert first.returncode == 0, log_a
    out["time_a"] = time.monotonic() - start
    out["cpu_a"] = _children_cpu() - cpu
    out["log_a"] = log_a

    # run B, killed once a response job has started
    start = time.monotonic()
    killed = _start(b, cores=2)
    response_logs = b / "results" / "optimal" / "logs" / "response"
    _wait_for(lambda: response_logs.is_dir() and any(response_logs.rglob("*.log")), 300,
              "a response job of run B")
    os.killpg(killed.pid, signal.SIGKILL)
    killed.communicate(timeout=60)
    out["time_to_kill"] = time.monotonic() - start
    out["at_kill"] = _files(b)
    out["incomplete_at_kill"] = _incomplete(b)

    # the plain rerun (what a user types first), then the documented resume
    out["plain"] = run_snakemake(OPTIONS, cwd=b, check=False)
    cpu = _children_cpu()
    start = time.monotonic()
    run_snakemake(["--unlock", *OPTIONS], cwd=b)
    resumed = run_snakemake(["--rerun-incomplete", *OPTIONS], cwd=b)
    out["time_resume"] = time.monotonic() - start
    out["cpu_resume"] = _children_cpu() - cpu
    out["log_resume"] = resumed.stdout + resumed.stderr
    out["folders"] = folders
    report = (f"run A {out['time_a']:.1f} s, CPU {out['cpu_a']:.1f} s ({_jobs(log_a)} jobs); "
              f"run B killed after {out['time_to_kill']:.1f} s; resume "
              f"{out['time_resume']:.1f} s, CPU {out['cpu_resume']:.1f} s "
              f"({_jobs(out['log_resume'])} jobs)")
    print(report)
    (tmp_path_factory.getbasetemp() / "interrupted_figures.txt").write_text(report + "\n")
    return out


def test_second_run_in_the_same_folder_is_refused(runs):
    """Kind: invariant of Snakemake's lock. A second run in a folder whose run is under way
    exits non-zero with Snakemake's lock message, before running any job; the first run's
    results are intact (they equal run B's: test_resumed_run_equals_uninterrupted_run).
    Snakemake checks the files of jobs under way before it takes the lock: a second run that
    starts while a job of the first is writing refuses on those files instead ("Incomplete
    files ... --rerun-incomplete"), with the same effect."""
    second = runs["second"]
    assert runs["second_ended_before_first"], "run A ended before the second run was refused"
    assert second.returncode != 0
    text = second.stdout + second.stderr
    assert LOCKED in text or INCOMPLETE in text, text[-2000:]
    assert not _job_outputs(second.stdout + second.stderr)


def test_the_kill_hit_the_response_stage(runs):
    """Kind: precondition of the resume checks. At the kill, a response job had started and
    its result was not written, while earlier stages had finished."""
    at_kill = runs["at_kill"]
    assert not [f for f in at_kill if "/response/" in f], "the response was written"
    assert any("/basis/" in f for f in at_kill)


def test_plain_rerun_after_a_kill_stops_and_names_the_remedy(runs):
    """Kind: documented behaviour (README, "Interrupted and concurrent runs"). A SIGKILL leaves
    Snakemake's lock and its marks on the outputs of the killed jobs: the plain rerun runs no
    job and stops, exit status non-zero, with the lock message (``--unlock``) or, when a killed
    job had begun a file Snakemake checks first, the incomplete-files message
    (``--rerun-incomplete``); the README's two commands clear both."""
    plain = runs["plain"]
    text = plain.stdout + plain.stderr
    assert plain.returncode != 0
    assert (LOCKED in text and "--unlock" in text) or INCOMPLETE in text
    assert not _job_outputs(text)


def test_resumed_run_equals_uninterrupted_run(runs):
    """Kind: reproducibility (exact). Run B (``--cores 2``, killed, resumed) and run A
    (``--cores 1``, another job order) hold the same files; every NetCDF file identical
    (values bit for bit, coordinates, every attribute: provenance included, nothing
    timestamped), every other file byte-equal."""
    a, b = runs["folders"]["a"], runs["folders"]["b"]
    files_a, files_b = _files(a), _files(b)
    assert sorted(files_a) == sorted(files_b)
    assert any(f.endswith(".nc") for f in files_a)
    for rel in files_a:
        if rel.endswith(".nc"):
            xr.testing.assert_identical(read_dataset(a / rel), read_dataset(b / rel))
        else:
            assert (a / rel).read_bytes() == (b / rel).read_bytes(), rel


def test_resume_recomputes_only_unfinished_jobs(runs):
    """Kind: invariant of the resume. Every result finished before the kill (written, and not
    marked incomplete by Snakemake) is the same file after the resume (inode and mtime in ns),
    no job of the resume names one as output, and the resume's jobs with the finished ones
    make up run A's jobs."""
    b = runs["folders"]["b"]
    at_kill, incomplete = runs["at_kill"], runs["incomplete_at_kill"]
    after = _files(b)
    for rel, before in at_kill.items():
        if rel in incomplete or Path(rel).name.endswith(".tmp"):
            continue
        assert (after[rel].st_ino, after[rel].st_mtime_ns) == (before.st_ino,
                                                               before.st_mtime_ns), rel
    everything = set(_job_outputs(runs["log_a"]))
    # a directory output is complete once Snakemake wrote its timestamp file in it
    finished = {o for o in everything if o not in incomplete
                and (o in at_kill or f"{o}/.snakemake_timestamp" in at_kill)}
    rerun = set(_job_outputs(runs["log_resume"]))
    assert rerun, "the resume ran no job"
    assert not rerun & finished
    assert rerun | finished == everything


def test_no_temporary_file_is_left(runs):
    """Kind: invariant of :func:`pipeline.io.write_dataset` after a kill and a resume: no
    ``.NAME.*.tmp`` file remains under results/ (a killed writer's file is removed by the
    rerun of its job)."""
    b = runs["folders"]["b"]
    left = [str(p) for p in (b / "results").rglob(".*.tmp")]
    assert not left


def test_write_dataset_removes_a_killed_writers_temporary_file(tmp_path):
    """Kind: invariant (unit). A temporary file a killed write of the same result left behind
    is removed by the next write of that result; another result's is not touched."""
    name = next(iter(RESULTS))
    ds = xr.Dataset({name: ((), 1.0, {"units": RESULTS[name].units,
                                      "long_name": RESULTS[name].long_name})})
    stale = tmp_path / ".x.nc.abc123.tmp"
    other = tmp_path / ".y.nc.abc123.tmp"
    stale.write_bytes(b"partial")
    other.write_bytes(b"partial")
    write_dataset(ds, tmp_path / "x.nc", stage="test", config_slice={})
    assert not stale.exists()
    assert other.exists()
    assert read_dataset(tmp_path / "x.nc")[name].item() == 1.0
