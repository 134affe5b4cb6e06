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
