"""The report of the small study: content, self-contained images, and a headless-browser
rendering (Chromium from the system's packages, installed by .ci/run)."""

from __future__ import annotations

import base64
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
    assert 'alt="Reconstructed load histories over one common period at 6000 rpm"' in page
    assert len(re.findall(r'alt="Bearing \w+ F\w: load histories of the cases', page)) == 3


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
