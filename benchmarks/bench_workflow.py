"""End-to-end benchmark of a whole study through Snakemake (issue #13, item 8).

    python benchmarks/bench_workflow.py                      # the default study, 2 cores
    python benchmarks/bench_workflow.py --cores 4 --config my_study.yaml --skip-warm
    python benchmarks/bench_workflow.py --output /tmp/workflow.json

In a temporary folder holding only a copy of the study file (the other entries of the study
file's folder are linked beside it, so that its relative paths still resolve), it runs the
repository's Snakefile (``python -m snakemake -s Snakefile --configfile study --cores N``):

1. **cold**: the whole study from nothing: wall time, jobs, the largest job's peak resident
   memory (``VmHWM`` of the job's Python process), seconds per rule (sum, max and CPU over its
   jobs), and the bytes of ``results/`` per stage folder (``results/<case>/<stage>/``);
2. **warm**: the same folder after adding one 21-speed block to ``operating.speeds_rpm``
   (spanning the sweep, so that no band top and no other block changes): wall time and the
   jobs Snakemake runs, per rule;
3. **no change**: the same command once more; it must plan nothing;
4. **import overhead**: ``python -c "import pipeline.stages.X"`` per stage module (warm file
   cache, best of 3), beside a bare ``python -c pass``.

Job times and memory come from watching the processes under Snakemake (``/proc``, every
0.05 s; Linux only): nothing is added to the workflow and nothing is written to ``results/``
beyond what a normal run writes. A job's time is its Python process's life (start from
``/proc/<pid>/stat``, end at its last sighting: ≤ 0.05 s late). The table is printed and
written as JSON to ``benchmarks/results/workflow.json`` (or ``--output``). The cold default
study takes about 5–6 minutes on 2 shared cores.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
DEFAULT_CONFIG = REPO / "config" / "config.yaml"
DEFAULT_OUTPUT = REPO / "benchmarks" / "results" / "workflow.json"
#: Name of the speed block the warm step adds.
ADDED_BLOCK = "bench_added"
CLOCK_TICKS = os.sysconf("SC_CLK_TCK")
STAGE_MODULE = re.compile(r"pipeline\.stages\.(\w+)")


@dataclass
class Job:
    """One job's Python process as seen under ``/proc``: seconds on the boot clock."""

    pid: int
    rule: str
    start: float
    end: float
    cpu: float = 0.0
    peak_rss_mb: float = 0.0


@dataclass
class Watch:
    """Samples the descendants of one process (the Snakemake run) until stopped."""

    root: int
    interval: float = 0.05
    jobs: dict[int, Job] = field(default_factory=dict)
    root_peak_mb: float = 0.0
    _stop: threading.Event = field(default_factory=threading.Event)

    def _stat(self) -> dict[int, list[str]]:
        stats = {}
        for entry in os.scandir("/proc"):
            if not entry.name.isdigit():
                continue
            try:
                text = Path(entry.path, "stat").read_text()
            except OSError:
                continue
            stats[int(entry.name)] = text[text.rindex(")") + 2:].split()
        return stats

    def poll(self) -> None:
        now = time.clock_gettime(time.CLOCK_BOOTTIME)
        stats = self._stat()
        children = defaultdict(list)
        for pid, fields in stats.items():
            children[int(fields[1])].append(pid)
        todo, seen = [self.root], set()
        while todo:
            pid = todo.pop()
            seen.add(pid)
            todo.extend(children.get(pid, ()))
        for pid in seen:
            peak = _peak_rss_mb(pid)
            if pid == self.root:
                self.root_peak_mb = max(self.root_peak_mb, peak)
                continue
            fields = stats[pid]
            job = self.jobs.get(pid)
            if job is None:
                match = _stage_of(pid)
                if match is None:
                    continue
                job = Job(pid, match, start=int(fields[19]) / CLOCK_TICKS, end=now)
                self.jobs[pid] = job
            job.end = now
            job.cpu = (int(fields[11]) + int(fields[12])) / CLOCK_TICKS
            job.peak_rss_mb = max(job.peak_rss_mb, peak)

    def run(self) -> None:
        while not self._stop.is_set():
            self.poll()
            self._stop.wait(self.interval)

    def stop(self) -> None:
        self._stop.set()


def _stage_of(pid: int) -> str | None:
    """The stage module a process runs (``python -m pipeline.stages.X``), else None."""
    try:
        argv = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
    except OSError:
        return None
    if b"-m" not in argv or not Path(argv[0].decode()).name.startswith("python"):
        return None  # the shell (bash -c ...) that starts the job is not the job
    match = STAGE_MODULE.fullmatch(argv[argv.index(b"-m") + 1].decode())
    return match.group(1) if match else None


def _peak_rss_mb(pid: int) -> float:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return 0.0


def environment() -> dict[str, str]:
    """The environment of every run: this repository's ``pipeline`` first on the path."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", MPLBACKEND="Agg")
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH")]))
    return env


def snakemake(folder: Path, study: Path, cores: int, log: Path) -> dict:
    """One Snakemake run in ``folder``: wall time [s], jobs per rule (from the processes
    seen), their times and peak memory; Snakemake's output goes to ``log``."""
    command = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"),
               "--configfile", str(study), "--cores", str(cores)]
    start = time.perf_counter()
    with log.open("w") as out:
        process = subprocess.Popen(command, cwd=folder, env=environment(), stdout=out,
                                   stderr=subprocess.STDOUT)
        watch = Watch(process.pid)
        thread = threading.Thread(target=watch.run, daemon=True)
        thread.start()
        status = process.wait()
        watch.stop()
        thread.join()
    wall = time.perf_counter() - start
    text = log.read_text()
    if status:
        raise SystemExit(f"snakemake failed ({status}); see {log}:\n{text[-3000:]}")
    planned = {m.group(1): int(m.group(2)) for m in
               re.finditer(r"^(\w+)\s+(\d+)$", _job_stats(text), re.MULTILINE)}
    planned.pop("total", None)
    planned.pop("all", None)
    rules: dict[str, dict] = {}
    for job in watch.jobs.values():
        entry = rules.setdefault(job.rule, {"jobs": 0, "sum_s": 0.0, "max_s": 0.0,
                                            "cpu_s": 0.0, "peak_rss_mb": 0.0})
        seconds = job.end - job.start
        entry["jobs"] += 1
        entry["sum_s"] += seconds
        entry["max_s"] = max(entry["max_s"], seconds)
        entry["cpu_s"] += job.cpu
        entry["peak_rss_mb"] = max(entry["peak_rss_mb"], job.peak_rss_mb)
    largest = max(watch.jobs.values(), key=lambda j: j.peak_rss_mb, default=None)
    return {
        "wall_s": wall,
        "jobs": sum(planned.values()),
        "jobs_seen": len(watch.jobs),
        "planned": planned,
        "nothing_to_do": "Nothing to be done" in text,
        "peak_job_rss_mb": largest.peak_rss_mb if largest else 0.0,
        "peak_job_rule": largest.rule if largest else None,
        "snakemake_rss_mb": watch.root_peak_mb,
        "job_cpu_s": sum(job.cpu for job in watch.jobs.values()),
        "rules": dict(sorted(rules.items())),
    }


def _job_stats(text: str) -> str:
    """The first "Job stats" table of Snakemake's output (empty when nothing runs)."""
    match = re.search(r"Job stats:\n(.*?)\n\n", text, re.DOTALL)
    return match.group(1) if match else ""


def bytes_per_stage(results: Path) -> dict[str, int]:
    """Bytes under ``results/`` per stage folder: ``results/<case>/<stage>/`` summed over the
    cases (``logs`` apart), ``results/report/`` as ``report``."""
    sizes: dict[str, int] = defaultdict(int)
    for path in results.rglob("*"):
        if not path.is_file():
            continue
        parts = path.relative_to(results).parts
        stage = parts[0] if parts[0] == "report" or len(parts) < 3 else parts[1]
        sizes[stage] += path.stat().st_size
    return dict(sorted(sizes.items()))


def stage_modules() -> list[str]:
    """The stage modules (``pipeline/stages/*.py`` with a command line)."""
    return sorted(p.stem for p in (REPO / "pipeline" / "stages").glob("*.py")
                  if "def main(" in p.read_text())


def import_seconds(statement: str, repeat: int = 3) -> float:
    """Best wall time [s] of ``python -c statement`` over ``repeat`` runs after one warm-up."""
    command = [sys.executable, "-c", statement]
    subprocess.run(command, env=environment(), check=True)
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(command, env=environment(), check=True)
        best = min(best, time.perf_counter() - start)
    return best


def import_overhead() -> dict[str, float]:
    """Seconds of ``python -c "import pipeline.stages.X"`` per stage, and a bare start."""
    out = {"(python -c pass)": import_seconds("pass")}
    for module in stage_modules():
        out[module] = import_seconds(f"import pipeline.stages.{module}")
    return out


def prepare_folder(folder: Path, config: Path) -> Path:
    """``folder`` with a copy of the study file and links to its siblings; the copy's path."""
    for entry in config.parent.iterdir():
        if entry.name not in (config.name, "results", ".snakemake"):
            (folder / entry.name).symlink_to(entry)
    study = folder / config.name
    shutil.copyfile(config, study)
    return study


def add_speed_block(study: Path) -> dict | None:
    """Add one 21-speed block spanning the sweep to the study file; the block, or None when
    ``operating.speeds_rpm`` holds no ``{start, stop, num}`` block."""
    data = yaml.safe_load(study.read_text())
    blocks = data.get("operating", {}).get("speeds_rpm")
    if not isinstance(blocks, list) or not all(isinstance(b, dict) and "start" in b
                                               for b in blocks):
        return None
    block = {"name": ADDED_BLOCK, "start": min(float(b["start"]) for b in blocks),
             "stop": max(float(b.get("stop", b["start"])) for b in blocks), "num": 21}
    blocks.append(block)
    study.unlink()  # a link-free copy: the original stays as it was
    study.write_text(yaml.safe_dump(data, sort_keys=False))
    return block


def _fmt_rules(rules: dict) -> list[str]:
    lines = [f"  {'rule':<15}{'jobs':>5}{'sum s':>9}{'max s':>8}{'cpu s':>9}{'peak MB':>9}"]
    for rule, e in rules.items():
        lines.append(f"  {rule:<15}{e['jobs']:>5}{e['sum_s']:>9.1f}{e['max_s']:>8.2f}"
                     f"{e['cpu_s']:>9.1f}{e['peak_rss_mb']:>9.0f}")
    return lines


def _fmt_run(name: str, run: dict) -> list[str]:
    return [f"{name}: {run['wall_s']:.1f} s wall, {run['jobs']} jobs "
            f"({run['jobs_seen']} seen), {run['job_cpu_s']:.0f} s job CPU, largest job "
            f"{run['peak_job_rss_mb']:.0f} MB ({run['peak_job_rule']}), Snakemake itself "
            f"{run['snakemake_rss_mb']:.0f} MB"]


def report(result: dict) -> str:
    """The printed table."""
    lines = [f"study {result['config']}, {result['cores']} cores"]
    lines += _fmt_run("cold", result["cold"]) + _fmt_rules(result["cold"]["rules"])
    lines.append("  results bytes per stage: " + ", ".join(
        f"{k} {v / 1e6:.2f} MB" for k, v in result["bytes"].items())
        + f"; total {sum(result['bytes'].values()) / 1e6:.1f} MB")
    if "warm" in result:
        lines += _fmt_run(f"warm (+{result['added_block']['num']} speeds)", result["warm"])
        lines.append("  planned: " + ", ".join(f"{k} {v}" for k, v in
                                               result["warm"]["planned"].items()))
        rerun = result["no_change"]
        lines.append(f"no change: {rerun['wall_s']:.1f} s wall, {rerun['jobs']} jobs "
                     f"({'nothing to be done' if rerun['nothing_to_do'] else 'RAN JOBS'})")
    lines.append("import overhead per job (python -c 'import pipeline.stages.X', best of 3):")
    lines += [f"  {k:<18}{v:>6.2f} s" for k, v in result["imports"].items()]
    rules = result["cold"]["rules"]
    spent = sum(e["jobs"] * result["imports"].get(rule, 0.0) for rule, e in rules.items())
    lines.append(f"  cold run: {spent:.0f} s of imports (jobs x import time) in "
                 f"{sum(e['sum_s'] for e in rules.values()):.0f} s of job time")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--config", type=Path, default=DEFAULT_CONFIG,
                        help="study file (default: config/config.yaml)")
    parser.add_argument("--skip-warm", action="store_true",
                        help="only the cold run (no added block, no rerun)")
    parser.add_argument("--output", type=Path, default=DEFAULT_OUTPUT)
    parser.add_argument("--keep", action="store_true", help="keep the temporary folder")
    args = parser.parse_args(argv)
    config = args.config.resolve()
    result: dict = {"config": str(config), "cores": args.cores,
                    "date": time.strftime("%Y-%m-%d %H:%M")}
    folder = Path(tempfile.mkdtemp(prefix="bench_workflow_"))
    try:
        study = prepare_folder(folder, config)
        result["cold"] = snakemake(folder, study, args.cores, folder / "cold.log")
        result["bytes"] = bytes_per_stage(folder / "results")
        if not args.skip_warm:
            block = add_speed_block(study)
            if block is None:
                print("no {start, stop, num} speed blocks: warm rerun skipped")
            else:
                result["added_block"] = block
                result["warm"] = snakemake(folder, study, args.cores, folder / "warm.log")
                result["no_change"] = snakemake(folder, study, args.cores,
                                                folder / "no_change.log")
    finally:
        if args.keep:
            print(f"kept {folder}")
        else:
            shutil.rmtree(folder, ignore_errors=True)
    result["imports"] = import_overhead()
    text = report(result)
    print(text)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(result, indent=1) + "\n")
    print(f"written {args.output}")
    return 0 if result.get("no_change", {"nothing_to_do": True})["nothing_to_do"] else 1


if __name__ == "__main__":
    sys.exit(main())
