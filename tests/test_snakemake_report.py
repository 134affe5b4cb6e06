"""Snakemake's own report (``snakemake --report``, README): it builds on a completed run, lists
every figure the run drew and the study report, each with its caption, and opens with the
workflow description (report/workflow.rst)."""

from __future__ import annotations

import html
import json
import re
import zipfile
from pathlib import Path

import pytest

from pipeline.paths import PATTERNS

from support import REPO, run_snakemake

#: Caption file (under report/captions/) of each rule whose outputs the report lists.
CAPTIONS = {"ste_figure": "ste_stiffness.rst", "model_figure": "drivetrain.rst",
            "modes": "critical_modes.rst", "report": "report.rst"}

#: ``report(wf.PATTERNS["kind"], caption="...")`` in a rule file.
REPORT_FLAG = re.compile(r'report\(wf\.PATTERNS\["(\w+)"\],\s*caption="([^"]+)"')


def _script(page: str, name: str, variable: str):
    """The JSON value assigned to ``variable`` in the ``<script id=name>`` block of the
    report page."""
    block = page.split(f'<script id="{name}">', 1)[1].split("</script>", 1)[0].strip()
    return json.loads(block.removeprefix(f"var {variable} = ").removesuffix(";"))


def _plain(text: str) -> str:
    """Whitespace-collapsed text, without HTML tags and entities nor rST literal quotes."""
    text = html.unescape(re.sub(r"<[^>]+>", "", text)).replace("``", "")
    return " ".join(text.split())


def _expected_caption(rule: str, wildcards: dict[str, str]) -> str:
    """The caption file of ``rule`` with Snakemake's templating of the wildcards done by hand
    (``{{ snakemake.wildcards.name }}`` -> the value), as plain text."""
    text = (REPO / "report" / "captions" / CAPTIONS[rule]).read_text(encoding="utf-8")
    text = re.sub(r"\{\{\s*snakemake\.wildcards\.(\w+)\s*\}\}", lambda m: wildcards[m[1]], text)
    return _plain(text)


def test_every_figure_pattern_is_flagged_for_the_report_with_a_caption():
    """Invariant of the rule files (no run): every figure and HTML pattern of pipeline.paths
    is an output flagged ``report(...)`` with a caption file that exists."""
    flagged = {}
    for path in sorted((REPO / "rules").glob("*.smk")):
        for kind, caption in REPORT_FLAG.findall(path.read_text(encoding="utf-8")):
            flagged[kind] = (path.parent / caption).resolve()
    figures = {k for k, v in PATTERNS.items() if v.endswith((".png", ".html"))}
    assert set(flagged) == figures
    assert all(caption.is_file() for caption in flagged.values()), flagged
    assert {c.name for c in flagged.values()} == set(CAPTIONS.values())


@pytest.mark.workflow
def test_snakemake_report_lists_every_figure_with_its_caption(small_run, tmp_path):
    """End to end on the completed small run: ``--report report.zip`` exits 0; its results are
    exactly the run's PNG files and the study report, each from a rule of CAPTIONS, and each
    caption is that rule's caption file with the job's wildcards filled in (exact text, tags
    and rST quotes aside); the workflow description names the study's cases and points to
    results/report/index.html."""
    archive = tmp_path / "report.zip"
    run_snakemake(["--configfile", "study.yaml", "--report", str(archive)], cwd=small_run)
    assert archive.is_file()
    with zipfile.ZipFile(archive) as bundle:
        page = bundle.read("report/report.html").decode("utf-8")
        raw = {Path(n).name for n in bundle.namelist() if n.startswith("report/data/raw/")}
    results = _script(page, "results", "results")
    drawn = {p.relative_to(small_run).as_posix() for p in (small_run / "results").rglob("*.png")}
    assert drawn and set(results) == drawn | {PATTERNS["report"]}
    assert raw == {Path(p).name for p in results}
    for path, entry in results.items():
        rule = entry["job_properties"]["rule"]
        wildcards = dict(item.split("=", 1) for item in
                         entry["job_properties"]["wildcards"].split(", ") if item)
        assert rule in CAPTIONS, path
        assert "{{" not in entry["caption"], path
        assert _plain(entry["caption"]) == _expected_caption(rule, wildcards), path
        assert all(value in _plain(entry["caption"]) for value in wildcards.values()), path
    description = _plain(_script(page, "workflow-desc", "workflow_desc"))
    assert PATTERNS["report"] in description
    assert all(f" {case}," in description or f" {case} (" in description
               for case in {p.split("/")[1] for p in drawn})
