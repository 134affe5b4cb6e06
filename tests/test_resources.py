"""Memory of the workflow's jobs (issue #15, item 7): the harmonic balance sums each speed
chunk into its lines (second method: the former whole-block path), the announced memory of
every rule (pipeline/resources.py) and a measured small study within it."""

from __future__ import annotations

import math
import re
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import yaml

from pipeline import resources
from pipeline.config.load import load_yaml
from pipeline.dynamics import harmonic_balance
from pipeline.dynamics.harmonic_balance import (
    prepare,
    solve_harmonic_balance,
    solve_reduced,
)
from pipeline.dynamics.model import displacement_output
from pipeline.dynamics.options import SolverOptions
from pipeline.dynamics.receptances import receptance_chunks
from pipeline.dynamics.reduced_problem import apply_coupling
from pipeline.dynamics.result import finish_response
from pipeline.study.cases import prepare_study

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))
import bench_load  # noqa: E402
from large_gearbox import large_gearbox  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent / "dynamics"))
from test_two_meshes import RATIO, toy  # noqa: E402


def _whole_block(system, meshes, fe, outputs, options):
    """The former path of solve_harmonic_balance: the lattice coefficients and the output
    coefficients at every lattice point of every speed held to the end, then summed into
    lines at once (finish_response)."""
    fe, prob, basis, static = prepare(system, meshes, fe, options, None)
    y, yo = [], []
    for _sl, h, out_fn in receptance_chunks(system, prob, fe, outputs, options.reduction,
                                            basis, options.spin(None), static):
        yc = solve_reduced(prob, h)
        y.append(yc)
        yo.append(out_fn(prob.forcing[None] - apply_coupling(prob, yc)))
    return finish_response(system, meshes, prob, np.concatenate(y), np.concatenate(yo), fe,
                           outputs, f"harmonic_balance/{options.reduction}",
                           {"lattice_points": prob.lattice.size,
                            "collisions": len(prob.groups.collisions()),
                            "shaft_dimensions": prob.lattice.n_shaft},
                           basis, None, "monodromy", "nan", None)


@pytest.mark.parametrize("budget", [2e8, 3e5])  # one chunk; several chunks of speeds
def test_chunked_harmonic_balance_matches_whole_block(monkeypatch, budget):
    """Second method: the response summed per speed chunk equals the former whole-block
    path on the 3-inertia two-mesh toy at 7 speeds through a resonance (harmonics 4),
    every line of the DTE, mesh force and displacement outputs to 1e-12 of the largest
    line (round-off), and the same stability verdicts and margins."""
    system, meshes, _freqs = toy()
    fe1 = np.linspace(300.0, 1500.0, 7)
    fe = np.column_stack([fe1, RATIO * fe1])
    outputs = [displacement_output("q", [0, 1, 2], 3)]
    options = SolverOptions(harmonics=4)
    seen = []

    def chunks(*args, **kwargs):
        for item in receptance_chunks(*args, budget_bytes=budget, **kwargs):
            seen.append(item[0])
            yield item

    monkeypatch.setattr(harmonic_balance, "receptance_chunks", chunks)
    new = solve_harmonic_balance(system, meshes, fe, outputs, options)
    old = _whole_block(system, meshes, fe, outputs, options)
    assert (len(seen) > 1) == (budget < 1e6)
    for name in ("frequencies", "mesh_frequencies", "dte", "mesh_force"):
        a, b = getattr(new, name), getattr(old, name)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(b).max(), err_msg=name)
    np.testing.assert_allclose(new.outputs["q"], old.outputs["q"], rtol=0,
                               atol=1e-12 * np.abs(old.outputs["q"]).max())
    np.testing.assert_array_equal(new.stable, old.stable)
    np.testing.assert_allclose(new.stability_margin, old.stability_margin, rtol=1e-9,
                               atol=1e-14)
    assert new.diagnostics == old.diagnostics
    assert new.stability_reason == old.stability_reason


# ------------------------------------------------------------------ announced memory per rule


def _case(cfg: dict, tmp_path: Path):
    return prepare_study(cfg, tmp_path).case("base")


def test_line_count_closed_form(tmp_path):
    """Closed form: one mesh has N + 1 one-sided lines (0, fe, …, N fe); two meshes at
    fe₁/fe₀ = 24/36 = 2/3 (the generator's first two stages) at N = 1 have the lines
    |k₀ + 2k₁/3| ∈ {0, 1/3, 2/3, 1, 5/3}: 5; at N = 2, |k₀ + 2k₁/3| over |k| ≤ 2 gives
    {0, 1/3, …, 10/3} less 3: every multiple of 1/3 up to 10/3 except 3 (k₀ = 2 and k₁ = 2
    give 10/3; 3 needs k₀ = 3 or k₁ = 4.5): 10 lines. Exact integers."""
    one = large_gearbox(stages=1, elements_per_shaft=6, speeds=3, harmonics=4)
    assert resources.line_count(_case(one, tmp_path)) == 5
    two = large_gearbox(stages=2, elements_per_shaft=6, speeds=3, harmonics=1)
    assert resources.line_count(_case(two, tmp_path)) == 5
    two["solver"]["harmonics"] = 2
    assert resources.line_count(_case(two, tmp_path)) == 10


def test_every_rule_announces_memory_and_threads():
    """Invariant: every rule of rules/*.smk but ``all`` announces ``threads`` and
    ``resources: mem_mb`` through pipeline.resources with its own name, and has figures
    there (exact text)."""
    names = []
    for path in sorted((REPO / "rules").glob("*.smk")):
        text = path.read_text()
        for rule in re.findall(r"^rule (\w+):", text, re.MULTILINE):
            names.append(rule)
            assert f'threads: wf.resources.threads("{rule}")' in text, rule
            assert f'wf.resources.mem_mb("{rule}", STUDY, w, input.size_mb)' in text, rule
    assert sorted(names) == sorted(resources.RULES)


def test_response_memory_grows_with_its_block(tmp_path):
    """Invariant of the formula: the response's announcement grows with the speeds of its
    block by 16 n_l R bytes per speed (× per_result × MARGIN), its other terms fixed; the
    edge study's 2,000-speed block holds 16 · 2000 · 20 · (6·22 + 2·8) B = 94.72 MB of
    result (20 lines of the 8-mesh lattice at N = 1, closed form of the ratios 2/3, 1)."""
    edge = prepare_study(load_yaml(REPO / "examples" / "large" / "edge.yaml"),
                         REPO / "examples" / "large")
    case = edge.case("base")
    assert resources.line_count(case) == 20
    assert resources.response_result_mb(case, "sweep") == pytest.approx(94.72, rel=1e-12)
    w = SimpleNamespace(case="base", torque="400", block="sweep")
    fit = resources.RULES["response"]
    expected = resources.MARGIN * (fit.base + fit.per_input * 30.0 + fit.per_result * 94.72
                                   + fit.chunk)
    assert resources.mem_mb("response", edge, w, 30.0) == 50 * math.ceil(expected / 50)


@pytest.mark.workflow
def test_small_study_runs_within_its_announced_memory(tmp_path):
    """Measured check: the whole small study (one spur mesh of the large-gearbox generator,
    12 elements per shaft, 3 speeds, harmonic balance N = 2; 11 jobs, one per rule) through
    Snakemake, each job's peak resident memory (VmHWM of its process, benchmarks/bench_load.py)
    below the mem_mb Snakemake announced for it (MiB converted to MB), and 1 thread each."""
    study = large_gearbox(stages=1, elements_per_shaft=12, speeds=3, harmonics=2,
                          method="harmonic_balance")
    (tmp_path / "study.yaml").write_text(yaml.safe_dump(study, sort_keys=False))
    jobs, _wall, _text = bench_load.measure(tmp_path, tmp_path / "study.yaml", 2)
    assert sorted({j.rule for j in jobs}) == sorted(resources.RULES)
    assert len(jobs) == 11
    for job in jobs:
        assert job.mem_mb is not None, job
        assert job.peak_rss_mb > 50.0, job               # the process was seen
        assert job.threads == 1, job
    assert bench_load.over(jobs) == [], bench_load.table(bench_load.per_rule(jobs), _wall)


def test_oversize_job_is_named_before_it_starts(monkeypatch, capsys):
    """Exact text: a job announcing more than this machine's memory is named on stderr when
    Snakemake sizes it (before it starts; Snakemake itself would scale it down and run it),
    with its wildcards and the two figures; nothing is printed when it fits."""
    edge = prepare_study(load_yaml(REPO / "examples" / "large" / "edge.yaml"),
                         REPO / "examples" / "large")
    w = SimpleNamespace(case="base", torque="400", block="sweep")
    monkeypatch.setattr(resources, "machine_mem_mb", lambda: 1e6)
    announced = resources.mem_mb("response", edge, w, 10.0)
    assert capsys.readouterr().err == ""
    monkeypatch.setattr(resources, "machine_mem_mb", lambda: 500.0)
    assert resources.mem_mb("response", edge, w, 10.0) == announced
    err = capsys.readouterr().err
    assert (f"job response (case=base, torque=400, block=sweep) needs about {announced} MB, "
            "more than this machine's 500 MB") in err
