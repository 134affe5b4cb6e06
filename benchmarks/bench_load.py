"""Load benchmark (issue #15, item 7): each job's announced memory against its measured peak.

    python benchmarks/bench_load.py                                 # examples/large/edge.yaml
    python benchmarks/bench_load.py --config study.yaml --cores 1 --output /tmp/load.json

In a temporary folder holding a copy of the study file (its siblings linked beside it, as
in :mod:`bench_workflow`), it runs the repository's Snakefile once on the whole study
(``python -m snakemake -s Snakefile --configfile study --cores N``) and watches the jobs'
processes under ``/proc`` every 0.05 s (:class:`bench_workflow.Watch`: nothing is added to
the workflow). Per job it pairs

* the memory and threads Snakemake announced for it (the ``resources: … mem_mb=…`` and
  ``threads:`` of the job's entry in Snakemake's output, from :mod:`pipeline.resources`),
  matched to the process by the job's first output (the stage's ``--output``), with
* its measured peak resident memory (``VmHWM`` of the job's Python process, exact up to the
  last 0.05 s of the job) and its time (the process's life).

It prints one row per rule: jobs, the largest announced mem_mb, the largest measured max RSS,
the largest ratio measured/announced over the rule's jobs, the longest and the summed job
time and the summed CPU time; then the total wall time. The exit status is 1 when a job's
peak exceeded its announcement (or a job's announcement was not found), 0 otherwise. The
edge study (5 torques × 2,000 speeds of the 8-mesh large gearbox, 117 jobs) costs about
10 min of job CPU (the 5 responses 90 s CPU each); on the shared 2-core machine of 2026-12-20
(load 14–19) one response took 22 min wall. The measured table is in docs/resources.md §2.
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_workflow import REPO, Watch, environment, prepare_folder  # noqa: E402

DEFAULT_CONFIG = REPO / "examples" / "large" / "edge.yaml"
DEFAULT_OUTPUT = REPO / "benchmarks" / "results" / "load.json"
#: One job's entry in Snakemake's output: from "rule NAME:" up to the next blank line.
_ENTRY = re.compile(r"^(?:local)?rule (\w+):\n(.*?)(?:\n\n|\n\[|\Z)", re.MULTILINE | re.DOTALL)


@dataclass(frozen=True)
class JobLoad:
    """One job: its rule and first output, what it announced and what it used.

    mem_mb : announced memory [MB] (Snakemake's ``mem_mb``); threads : announced cores
    peak_rss_mb : measured peak resident memory of its Python process [MiB]
    seconds : the process's life [s]; cpu_s : its CPU time, user + system [s] (the figure
    that compares across loads of a shared machine)
    """

    rule: str
    output: str
    mem_mb: int | None
    threads: int
    peak_rss_mb: float
    seconds: float
    cpu_s: float


def announcements(log_text: str) -> dict[str, tuple[int | None, int]]:
    """First output → (mem_mb, threads) of every job entry in Snakemake's output."""
    found = {}
    for match in _ENTRY.finditer(log_text):
        body = match.group(2)
        output = re.search(r"^\s+output: ([^,\n]+)", body, re.MULTILINE)
        if output is None:
            continue
        mem = re.search(r"\bmem_mb=(\d+)", body)
        threads = re.search(r"^\s+threads: (\d+)", body, re.MULTILINE)
        found[output.group(1).strip()] = (int(mem.group(1)) if mem else None,
                                          int(threads.group(1)) if threads else 1)
    return found


def _output_of(pid: int) -> str | None:
    """The ``--output`` argument of a job's process (its first output), else None."""
    try:
        argv = Path(f"/proc/{pid}/cmdline").read_bytes().decode().split("\0")
    except OSError:
        return None
    return argv[argv.index("--output") + 1] if "--output" in argv else None


@dataclass
class OutputWatch(Watch):
    """:class:`bench_workflow.Watch` that also notes each job's ``--output`` (by pid)."""

    outputs: dict[int, str | None] = field(default_factory=dict)

    def poll(self) -> None:
        super().poll()
        for pid in self.jobs.keys() - self.outputs.keys():
            self.outputs[pid] = _output_of(pid)


def measure(folder: Path, study: Path, cores: int, targets: tuple[str, ...] = (),
            extra: tuple[str, ...] = ()) -> tuple[list[JobLoad], float, str]:
    """Run Snakemake on ``study`` in ``folder`` under the watch: the jobs, the wall time [s]
    and Snakemake's output (``targets``: files to make instead of the whole study; ``extra``:
    more Snakemake arguments)."""
    command = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"),
               "--configfile", str(study), "--cores", str(cores), *extra, *targets]
    log = folder / "snakemake.log"
    start = time.perf_counter()
    with log.open("w") as out:
        process = subprocess.Popen(command, cwd=folder, env=environment(), stdout=out,
                                   stderr=subprocess.STDOUT)
        watch = OutputWatch(process.pid)
        thread = threading.Thread(target=watch.run, daemon=True)
        thread.start()
        status = process.wait()
        watch.stop()
        thread.join()
    wall = time.perf_counter() - start
    text = log.read_text()
    if status:
        raise RuntimeError(f"snakemake failed ({status}); see {log}:\n{text[-3000:]}")
    announced = announcements(text)
    jobs = []
    for pid, job in sorted(watch.jobs.items(), key=lambda item: item[1].start):
        output = watch.outputs.get(pid) or ""
        mem, threads = announced.get(output, (None, 1))
        jobs.append(JobLoad(job.rule, output, mem, threads, job.peak_rss_mb,
                            job.end - job.start, job.cpu))
    return jobs, wall, text


def per_rule(jobs: list[JobLoad]) -> dict[str, dict]:
    """Per rule: jobs, largest announced mem_mb and threads, largest measured peak [MiB],
    largest ratio peak/announced, longest and summed time and summed CPU time [s]."""
    rules: dict[str, dict] = {}
    for job in jobs:
        entry = rules.setdefault(job.rule, {"jobs": 0, "mem_mb": 0, "threads": 0,
                                            "peak_rss_mb": 0.0, "ratio": 0.0, "max_s": 0.0,
                                            "sum_s": 0.0, "cpu_s": 0.0})
        entry["jobs"] += 1
        entry["mem_mb"] = max(entry["mem_mb"], job.mem_mb or 0)
        entry["threads"] = max(entry["threads"], job.threads)
        entry["peak_rss_mb"] = max(entry["peak_rss_mb"], job.peak_rss_mb)
        ratio = job.peak_rss_mb / job.mem_mb if job.mem_mb else float("inf")
        entry["ratio"] = max(entry["ratio"], ratio)
        entry["max_s"] = max(entry["max_s"], job.seconds)
        entry["sum_s"] += job.seconds
        entry["cpu_s"] += job.cpu_s
    return dict(sorted(rules.items()))


def table(rules: dict[str, dict], wall: float) -> str:
    """The printed table (MB = 10^6 bytes for mem_mb as Snakemake counts it, MiB measured)."""
    lines = [f"{'rule':<14}{'jobs':>5}{'threads':>8}{'announced mem_mb':>18}"
             f"{'max RSS MiB':>13}{'max ratio':>10}{'max s':>8}{'sum s':>8}{'CPU s':>8}"]
    for rule, e in rules.items():
        lines.append(f"{rule:<14}{e['jobs']:>5}{e['threads']:>8}{e['mem_mb']:>18}"
                     f"{e['peak_rss_mb']:>13.0f}{e['ratio']:>10.2f}{e['max_s']:>8.1f}"
                     f"{e['sum_s']:>8.1f}{e['cpu_s']:>8.1f}")
    lines.append(f"total: {sum(e['jobs'] for e in rules.values())} jobs, {wall:.0f} s wall")
    return "\n".join(lines)


def over(jobs: list[JobLoad]) -> list[JobLoad]:
    """The jobs whose peak exceeded their announced memory (or that announced none); MiB
    against MB counts the peak 4.9 % low, so the peak is converted to MB first."""
    return [j for j in jobs if j.mem_mb is None or j.peak_rss_mb * 1.048576 > j.mem_mb]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, default=DEFAULT_CONFIG,
                        help="study file (default: examples/large/edge.yaml)")
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--output", type=Path, default=DEFAULT_OUTPUT)
    parser.add_argument("--keep", action="store_true", help="keep the temporary folder")
    args = parser.parse_args(argv)
    config = args.config.resolve()
    folder = Path(tempfile.mkdtemp(prefix="bench_load_"))
    try:
        jobs, wall, _text = measure(folder, prepare_folder(folder, config), args.cores)
    finally:
        if args.keep:
            print(f"kept {folder}")
        else:
            shutil.rmtree(folder, ignore_errors=True)
    rules = per_rule(jobs)
    print(f"study {config}, {args.cores} cores, {time.strftime('%Y-%m-%d %H:%M')}")
    print(table(rules, wall))
    bad = over(jobs)
    for job in bad:
        print(f"OVER: {job.rule} {job.output}: {job.peak_rss_mb:.0f} MiB measured, "
              f"{job.mem_mb} MB announced")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps({"config": str(config), "cores": args.cores,
                                       "wall_s": wall, "rules": rules,
                                       "jobs": [asdict(j) for j in jobs]}, indent=1) + "\n")
    print(f"written {args.output}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
