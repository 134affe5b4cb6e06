"""Resource hints of the workflow's jobs: memory [MB] and cores per rule from the job's size.

Every rule of ``rules/*.smk`` announces ``resources: mem_mb`` and ``threads`` through
:func:`mem_mb` and :func:`threads` (as ``wf.resources.mem_mb(...)``), so that a cluster
scheduler (``profiles/slurm``: ``--mem``, ``--cpus-per-task``) or a local run with
``--resources mem_mb=N`` places the jobs. The figures come from the job's size, known when the
job is scheduled (docs/resources.md):

* the size of its input files, ``input.size_mb`` [MiB] (Snakemake evaluates the callable when
  the inputs exist): the model and basis files carry the degrees of freedom and the modes,
  the response files the speeds × lines × outputs the spectra, findings and report read;
* for the response job, whose result is made in the job, the speeds of its block n_s, the
  lines of the lattice n_l (:func:`line_count`) and the rows of its outputs and meshes
  R = 6 n_bearing + 2 n_mesh: the result held in memory is 16 n_s n_l R bytes (complex
  lines, :class:`pipeline.dynamics.result.Response`), plus the receptance chunk of the
  solvers, at most ``budget_bytes`` of :func:`pipeline.dynamics.receptances.receptance_chunks`
  (2·10⁸ B: the solvers split a block into speed chunks of that size, so a long block costs
  only its result, never more receptances).

The formula, per rule r (MB = 10⁶ bytes, Snakemake's unit),

    mem_mb = ceil₅₀( MARGIN · (BASE_r + IN_r · input_mb + OUT_r · result_mb + CHUNK_r) )

with BASE_r the measured peak of the rule's smallest job for the rules of fixed size (imports
and libraries, 110–200 MB) and the intercept of the fit for the findings and the report, IN_r
and OUT_r fitted to the measured peaks of the edge study (examples/large/edge.yaml: 5 torques
× 2,000 speeds of the 8-mesh large gearbox; findings and report also at 2 of its torques) and
a one-mesh study (benchmarks/bench_load.py; the table is docs/resources.md §2), CHUNK_r = 200 MB
for the response, and MARGIN = 1.3 over the fit (ceil₅₀: rounded up to a multiple of 50 MB). The
stages are single-threaded (one BLAS thread per job, set by the Snakefile): every rule
announces 1 thread. A job announcing more than this machine's memory is named on stderr
when Snakemake sizes it, before it starts (:func:`oversize_warning`).
"""

from __future__ import annotations

import itertools
import math
import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from pipeline.study.cases import Case, Study
from pipeline.study.layout import shaft_torques

__all__ = ["MARGIN", "RULES", "RuleMemory", "line_count", "machine_mem_mb", "mem_mb",
           "oversize_warning", "response_result_mb", "threads"]

#: factor over the fitted peak [1]
MARGIN = 1.3
#: the receptance chunk of the solvers [MB] (receptance_chunks' budget_bytes, 2e8 B)
CHUNK_MB = 200.0
#: lattices larger than this are not enumerated: their line count is bounded by P/2 + 1
MAX_ENUMERATED_POINTS = 2_000_000


@dataclass(frozen=True)
class RuleMemory:
    """Fitted memory of one rule's jobs (module docstring).

    base : fixed part [MB]; per_input : MB per MiB of input files [1];
    per_result : MB per MB of the response result made in the job [1]; chunk : the solvers'
    receptance chunk [MB] (response only)
    """

    base: float
    per_input: float = 0.0
    per_result: float = 0.0
    chunk: float = 0.0


#: the fitted figures per rule (docs/resources.md)
RULES: dict[str, RuleMemory] = {
    "ste": RuleMemory(110.0),
    "stiffness": RuleMemory(110.0),
    "ste_figure": RuleMemory(150.0),
    "model_figure": RuleMemory(170.0, per_input=1.0),
    "model": RuleMemory(170.0, per_input=1.0),
    "basis": RuleMemory(160.0, per_input=100.0),
    "modes": RuleMemory(200.0, per_input=16.0),
    "response": RuleMemory(160.0, per_input=8.0, per_result=4.0, chunk=CHUNK_MB),
    "spectra": RuleMemory(110.0, per_input=11.0),
    "findings": RuleMemory(420.0, per_input=4.0),
    "report": RuleMemory(800.0, per_input=4.0),
}


def line_count(case: Case) -> int:
    """One-sided lines n_l of the response lattice of ``case``: the distinct frequencies
    |Σ_m k_m fe_m| over the box |k_m| ≤ N (``solver.harmonics``, docs/solvers.md §2.1) at
    the mesh frequencies per input rpm fe_m ∝ z_driver,m / T_driver,m (lossless torque flow,
    :func:`pipeline.study.layout.shaft_torques`), to 1e-9 relative. Lattices above
    :data:`MAX_ENUMERATED_POINTS` points are bounded by P/2 + 1 lines. Shaft-order sidebands
    (``solver.shaft_harmonics``, excitations over several mesh periods) multiply the lines
    of each mesh line by up to 2J + 1; they are counted when an excitation has
    ``mesh_periods`` or a ``table`` method (an upper bound then)."""
    cfg = case.config
    n_harm = int(cfg["solver"]["harmonics"])
    per_unit = shaft_torques(cfg, 1.0, case.name)
    fe = np.array([cfg["gears"][m["driver"]]["teeth"] / per_unit[cfg["gears"][m["driver"]]
                                                                ["shaft"]]
                   for m in cfg["meshes"].values()])
    points = (2 * n_harm + 1) ** fe.size
    if points > MAX_ENUMERATED_POINTS:
        lines = points // 2 + 1
    else:
        grid = np.array(list(itertools.product(range(-n_harm, n_harm + 1), repeat=fe.size)))
        freq = np.abs(grid @ (fe / fe.max()))
        lines = np.unique(np.round(freq * 1e9)).size
    if _has_shaft_orders(cfg):
        lines *= 2 * int(cfg["solver"]["shaft_harmonics"]) + 1
    return int(lines)


def _has_shaft_orders(cfg: Mapping) -> bool:
    """True when an excitation spans more than one mesh period (shaft-order sidebands)."""
    for mesh in cfg["meshes"].values():
        excitation = mesh.get("excitation", {})
        if excitation.get("method") == "table" or excitation.get("mesh_periods", 1) != 1:
            return True
        if any(h.get("mesh_periods", 1) != 1 for h in excitation.get("harmonics", ())):
            return True
    return False


def response_result_mb(case: Case, block: str) -> float:
    """Result of one response job held in memory [MB]: 16 n_s n_l R bytes, n_s the speeds of
    ``block``, n_l :func:`line_count`, R = 6 n_bearing + 2 n_mesh rows (bearing loads, DTE
    and mesh force)."""
    speeds = next(len(b.speeds_rpm) for b in case.speed_blocks if b.name == block)
    rows = 6 * len(case.config["bearings"]) + 2 * len(case.config["meshes"])
    return 16.0 * speeds * line_count(case) * rows / 1e6


def mem_mb(rule: str, study: Study, wildcards, input_mb: float = 0.0) -> int:
    """Announced memory [MB] of one job of ``rule`` (module docstring's formula):
    ``wildcards`` of the job (case, torque, block where the rule has them), ``input_mb`` the
    size of its input files [MiB] (Snakemake's ``input.size_mb``)."""
    fit = RULES[rule]
    result = 0.0
    if fit.per_result:
        result = response_result_mb(study.case(wildcards.case), wildcards.block)
    need = fit.base + fit.per_input * float(input_mb) + fit.per_result * result + fit.chunk
    announced = int(50 * math.ceil(MARGIN * need / 50))
    warning = oversize_warning(rule, wildcards, announced, machine_mem_mb())
    if warning:
        print(warning, file=sys.stderr)
    return announced


def machine_mem_mb() -> float:
    """Physical memory of this machine [MB] (``SC_PHYS_PAGES`` × page size)."""
    return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") / 1e6


def oversize_warning(rule: str, wildcards, announced: int, machine_mb: float) -> str | None:
    """The message printed before a job starts that announces more memory than this machine
    has (Snakemake scales such a job down to ``--resources mem_mb`` and runs it: on this
    machine it would run out of memory); None when it fits."""
    if announced <= machine_mb:
        return None
    labels = dict(wildcards.items()) if hasattr(wildcards, "items") else vars(wildcards or {})
    where = ", ".join(f"{k}={v}" for k, v in labels.items())
    return (f"pipeline.resources: job {rule} ({where or 'the study'}) needs about {announced} "
            f"MB, more than this machine's {machine_mb:.0f} MB: run it on a larger node "
            f"(profiles/slurm) or split it (fewer speeds per block in operating.speeds_rpm, "
            f"fewer torques or cases per study)")


def threads(rule: str) -> int:
    """Cores of one job of ``rule``: 1 (the stages are single-threaded, one BLAS thread)."""
    if rule not in RULES:
        raise KeyError(f"no resource figures for rule {rule!r}")
    return 1
