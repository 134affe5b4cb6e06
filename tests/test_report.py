"""The report of the small study: content, self-contained images, and a headless-browser
rendering (Chromium from the system's packages, installed by .ci/run)."""

from __future__ import annotations

import base64
import html.parser
import json
import re
import shutil
import subprocess

import pytest
import yaml

from pipeline.study.cases import format_torque

pytestmark = pytest.mark.workflow


@pytest.fixture(scope="module")
def page(small_run):
    return (small_run / "results/report/index.html").read_text(encoding="utf-8")


def test_report_lists_every_case_torque_and_bearing(small_run, page):
    """End to end: the report names every case, torque and bearing of the study."""
    study = yaml.safe_load((small_run / "study.yaml").read_text())
    for case in study["cases"]:
        assert f'id="case-{case}"' in page
    text = re.sub(r'src="data:[^"]*"', "", page)  # embedded PNGs hold any digit string
    torques = ", ".join(format_torque(t) for t in study["operating"]["torques"])
    assert f'input torques [N·m]</td><td class="l">{torques}</td>' in text
    for bearing in study["bearings"]:
        assert f"Bearing {bearing}:" in page
    assert 'id="comparison"' in page
    assert "Critical speeds within the sweep" in page


def test_every_image_is_embedded_and_decodes(page):
    """Self-contained: every <img> is an embedded PNG (no file to go missing), none failed."""
    sources = re.findall(r'<img[^>]*src="([^"]*)"', page)
    assert len(sources) > 10
    for src in sources:
        assert src.startswith("data:image/png;base64,")
        assert base64.b64decode(src.split(",", 1)[1])[:8] == b"\x89PNG\r\n\x1a\n"
    assert 'class="warn">missing figure' not in page
    assert "figure not drawn" not in page


def test_report_opens_in_headless_chromium(small_run, tmp_path):
    """The page renders in headless Chromium without console errors or failed loads; a
    screenshot of its first page is taken."""
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        pytest.skip("chromium is not installed (.ci/run installs it from Debian's packages)")
    shot = tmp_path / "report.png"
    result = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
         "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", f"--user-data-dir={tmp_path / 'profile'}", "--enable-logging=stderr",
         "--v=0", "--window-size=1400,1800", f"--screenshot={shot}",
         (small_run / "results/report/index.html").as_uri()],
        capture_output=True, text=True, timeout=120)
    console = [line for line in result.stderr.splitlines() if "CONSOLE" in line
               or "Failed to load resource" in line or "net::ERR" in line]
    assert console == []
    assert shot.is_file() and shot.stat().st_size > 50_000


def test_histories_drawn_from_the_lines_when_none_is_stored(small_run, page):
    """End to end: by default (spectra.time_histories_rpm = []) no spectra file stores a
    time history, and the report still draws the histories at its reference speed (rebuilt
    from the lines, pipeline.signal.line_spectra.time_history) and the case comparison."""
    from pipeline.io import read_dataset

    files = sorted((small_run / "results").glob("*/spectra/T*/*.nc"))
    assert files
    for path in files:
        ds = read_dataset(path)
        assert "bearing_load_time" not in ds and "cycle_fraction" not in ds.dims
        assert "bearing_load_magnitude" not in ds
    worst = read_dataset(small_run / "results/report/findings.nc")
    speed = float(worst["finding_speed"].values[0])  # the default: the worst finding's speed
    assert f'alt="Reconstructed load histories over one common period at {speed:g} rpm"' in page
    bearings = len(yaml.safe_load((small_run / "study.yaml").read_text())["bearings"])
    assert len(re.findall(r'alt="Bearing \w+ F\w: load histories of the cases', page)) == \
        3 * bearings


def test_gears_and_meshes_section(small_run, page):
    """End to end: every case has its "Gears and meshes" section with, per mesh, both gears'
    diameters, the centre distance the ste file holds (mm, 3 decimals), the mesh frequency of
    the modes file and one row per torque whose STE peak-to-peak is the stiffness file's."""
    from pipeline.io import read_dataset

    study = yaml.safe_load((small_run / "study.yaml").read_text())
    text = re.sub(r'src="data:[^"]*"', "", page)
    assert text.count("<h3>Gears and meshes</h3>") == len(study["cases"])
    labels = [format_torque(t) for t in study["operating"]["torques"]]
    for case in study["cases"]:
        section = text.split(f'id="case-{case}"', 1)[1].split("<h3>Static transmission", 1)[0]
        modes = read_dataset(small_run / f"results/{case}/modes/T{labels[-1]}.nc")
        for mesh, cfg in study["meshes"].items():
            ste = read_dataset(small_run / f"results/{case}/ste/{mesh}/T{labels[-1]}.nc")
            assert f"<h4>Mesh {mesh} (" in section
            for gear in (cfg["driver"], cfg["driven"]):
                assert f"<th class=\"\">{gear}</th>" in section
            assert f"{float(ste['centre_distance']) * 1e3:.3f}</td>" in section
            per_rpm = float(modes["mesh_frequency_per_rpm"].sel(mesh=mesh))
            assert f"fe = {per_rpm:.6g} Hz per input rpm" in section
            for label in labels:
                k = read_dataset(small_run / f"results/{case}/stiffness/{mesh}/T{label}.nc")
                assert f">{1e6 * float(k['ste_peak_to_peak']):.4g}</td>" in section
    assert "centre distance a_w [mm]" in text and "mean cone distance R_m [mm]" in text


class _Outline(html.parser.HTMLParser):
    """Headings (h2, h3) and figure captions of a page, in order, with the case section each
    lies in (the last ``<h2 id="case-NAME">`` before it, or the h2's id)."""

    def __init__(self):
        super().__init__()
        self.items: list[tuple[str, str, str]] = []  # (section id, tag, text)
        self.section, self._tag, self._text = "", None, []

    def handle_starttag(self, tag, attrs):
        if tag == "h2":
            self.section = dict(attrs).get("id", "")
        if tag in ("h2", "h3", "figcaption", "p"):
            self._tag, self._text = tag, []

    def handle_data(self, data):
        if self._tag:
            self._text.append(data)

    def handle_endtag(self, tag):
        if tag == self._tag:
            self.items.append((self.section, tag, "".join(self._text)))
            self._tag = None


def _outline(page: str) -> list[tuple[str, str, str]]:
    parser = _Outline()
    parser.feed(page)
    return parser.items


def test_report_keys_steer_the_spectra_maps_and_comparison(small_run, tmp_path):
    """End to end (the small study's result files, the report rebuilt in process with
    report.speeds_rpm, torques, cases, reference_case, bearings and components set): the
    parsed page shows exactly those cases, the nearest computed speed (6000 rpm for 5990,
    named), the listed torque only, the listed bearings only, no torque × speed map (one
    torque), and the comparison against the reference case."""
    from pipeline.stages.report import build_report
    from pipeline.study.cases import prepare_study
    from pipeline.workflow import report_study

    study = yaml.safe_load((small_run / "study.yaml").read_text())
    study["report"].update(speeds_rpm=[5990.0], torques=[500.0], bearings=["B6", "B1"],
                           components=["Fz"], cases=["tabulated", "optimal"],
                           reference_case="optimal")
    summary = json.loads(report_study(prepare_study(study, small_run)))
    items = _outline(build_report(summary, small_run))
    sections = [s for s, tag, _ in items if tag == "h2"]
    assert sections == ["findings", "view", "case-tabulated", "case-optimal", "comparison"]
    for case in ("tabulated", "optimal"):
        heads = [t for s, tag, t in items if s == f"case-{case}" and tag == "h3"]
        assert [t for t in heads if t.startswith("Bearing-load spectra")] == [
            "Bearing-load spectra at 6000 rpm (T = 500 N·m)"]
        captions = [t for s, tag, t in items if s == f"case-{case}" and tag == "figcaption"]
        shown = {re.match(r"Bearing (\w+)", t).group(1) for t in captions
                 if t.startswith("Bearing ")}
        assert shown == {"B1", "B6"}
        assert sum(t.startswith("Bearing B6: magnitude and phase") for t in captions) == 1
        assert "Reconstructed load histories over one common period at 6000 rpm" in captions
        assert all("T = 500 N·m" in t for t in captions if "order tracks" in t
                   or "speed and frequency" in t)
        assert not any("RMS load over torque and speed" in t for t in captions)
    notes = " ".join(t for s, tag, t in items if s == "view" and tag == "p")
    assert ("case optimal: report.speeds_rpm 5990 rpm is not a computed speed; shown at the "
            "nearest computed speed 6000 rpm (block nominal)") in notes
    comparison = [(tag, t) for s, tag, t in items if s == "comparison"]
    assert comparison[0] == ("h2", "Case comparison (reference: case optimal)")
    assert ("h3", "T = 500 N·m, 6000 rpm") in comparison
    assert [t for tag, t in comparison if tag == "figcaption" and "overlaid" in t] == [
        "Bearing B6 Fz: spectra of the cases overlaid (the paper's figures 15–17)",
        "Bearing B1 Fz: spectra of the cases overlaid (the paper's figures 15–17)"]


def test_default_view_maps_every_bearing_at_the_worst_finding(small_run, page):
    """End to end, defaults: the spectra at the worst finding's speed and torque of each case
    (its first row in findings.nc, or the study's first), the torque × speed map of every
    bearing (two torques), every bearing in the comparison."""
    from pipeline.io import read_dataset

    study = yaml.safe_load((small_run / "study.yaml").read_text())
    findings = read_dataset(small_run / "results/report/findings.nc")
    cases = [str(c) for c in findings["finding_case"].values]
    items = _outline(page)
    for case in study["cases"]:
        row = cases.index(case) if case in cases else 0
        speed = float(findings["finding_speed"].values[row])
        torque = format_torque(float(findings["finding_torque"].values[row]))
        heads = [t for s, tag, t in items if s == f"case-{case}" and tag == "h3"]
        assert [t for t in heads if t.startswith("Bearing-load spectra")] == [
            f"Bearing-load spectra at {speed:g} rpm (T = {torque} N·m)"]
        captions = [t for s, tag, t in items if s == f"case-{case}" and tag == "figcaption"]
        maps = {t.split()[1] for t in captions if "RMS load over torque and speed" in t}
        assert maps == set(study["bearings"])
    overlaid = {t.split()[1] for s, tag, t in items if s == "comparison" and "overlaid" in t}
    assert overlaid == set(study["bearings"])
