"""The report of the small study: content, self-contained images, and a headless-browser
rendering (Chromium from the system's packages, installed by .ci/run)."""

from __future__ import annotations

import base64
import re
import shutil
import subprocess
from html import escape as html_escape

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


def _case_sections(page: str, cases) -> dict[str, str]:
    text = re.sub(r'src="data:[^"]*"', "", page)
    return {case: text.split(f'id="case-{case}"', 1)[1].split('id="case-', 1)[0]
            .split('id="comparison"', 1)[0] for case in cases}


def test_dominant_lines_table_leaves_out_lines_below_the_floor(small_run, page):
    """Second method (exact): the dominant-line table of every case at the reference speed
    holds, per bearing and component, the 3 largest dynamic lines above the noise floor
    (the findings file's, report.noise_floor) recomputed here from the result files with
    pipeline.signal.floor (|X| to 4 digits), and no other row: no row below the floor, none for
    a component whose lines are all round-off."""
    import numpy as np

    from pipeline.io import read_dataset
    from pipeline.signal.floor import bearing_load_above_floor
    from pipeline.stages.report import read_spectra

    study = yaml.safe_load((small_run / "study.yaml").read_text())
    floor = float(read_dataset(small_run / "results/report/findings.nc").attrs["noise_floor"])
    top = format_torque(study["operating"]["torques"][-1])
    components = study["report"]["components"]
    checked_empty = 0
    for case, section in _case_sections(page, study["cases"]).items():
        table = section.split("<h3>Dominant lines at 6000 rpm</h3>", 1)[1].split("</table>")[0]
        rows = [re.findall(r"<td[^>]*>([^<]*)</td>", r) for r in table.split("<tr>")[2:]]
        got = {(r[0], r[1], r[3], r[5]) for r in rows}
        ds = read_spectra(small_run, case, top, "nominal")
        s = int(np.argmin(np.abs(ds["speed"].values - 6000.0)))
        labels = [str(v) for v in ds["order_label"].values]
        comps = [str(c) for c in ds["component"].values]
        expect = set()
        for bearing in study["bearings"]:
            loads = ds["bearing_load"].sel(bearing=bearing).transpose(
                "speed", "component", "line").values[s]
            above = bearing_load_above_floor(loads, comps, np.array(labels) != "mean", floor)
            for comp in components:
                c = comps.index(comp)
                mag = np.where(above[c], np.abs(loads[c]), 0.0)
                best = [j for j in np.argsort(-mag) if mag[j] > 0][:3]
                checked_empty += not best
                expect |= {(bearing, comp, labels[j], f"{mag[j]:.4g}") for j in best}
        assert got == expect, case
        assert rows and all(len(r) == 7 for r in rows)
    assert checked_empty > 0  # some component of the small study carries only round-off


def test_critical_speeds_labelled_with_mode_and_order(small_run, page):
    """Closed form (exact strings): every row of the modes file's critical-speed table within
    the sweep (5900–6100 rpm) is named on the order cuts of its case as "<speed> rpm: mode j
    <label>, h·fe_m" (fe_m numbered in the spectra's mesh order); the small study has one."""
    from pipeline.io import read_dataset
    from pipeline.signal.lines import order_label

    study = yaml.safe_load((small_run / "study.yaml").read_text())
    top = format_torque(study["operating"]["torques"][-1])
    named = 0
    for case, section in _case_sections(page, study["cases"]).items():
        modes = read_dataset(small_run / f"results/{case}/modes/T{top}.nc")
        meshes = [str(m) for m in read_dataset(
            small_run / f"results/{case}/spectra/T{top}/nominal.nc")["mesh"].values]
        paragraph = section.split("<p>Critical speeds (dashed", 1)[1].split("</p>", 1)[0]
        for i in range(modes.sizes.get("critical", 0)):
            speed = float(modes["critical_speed"][i])
            if not 5900.0 <= speed <= 6100.0:
                continue
            orders = [0] * len(meshes)
            orders[meshes.index(str(modes["critical_mesh"].values[i]))] = int(
                modes["critical_harmonic"][i])
            text = (f"{speed:.0f} rpm: mode {int(modes['critical_mode'][i])} "
                    f"{modes['critical_label'].values[i]}, {order_label(orders)}")
            assert html_escape(text) in paragraph, (case, text, paragraph)
            named += 1
    assert named >= 1


def test_gear_dynamics_sections_and_captions(small_run, page):
    """End to end: every case has its mesh-dynamics curves (one figure per mesh), order cuts
    and waterfalls of every bearing, the RMS map of the dynamic part, and the comparison its
    dB differences against the first case (the default reference); every new figure's
    caption names the noise floor or the units."""
    study = yaml.safe_load((small_run / "study.yaml").read_text())
    first = sorted(study["cases"])[0]
    n = len(study["cases"])
    text = re.sub(r'src="data:[^"]*"', "", page)
    assert text.count("<h3>Dynamic factor, dynamic mesh force and dynamic transmission "
                      "error</h3>") == n
    assert len(re.findall(r'alt="Mesh \w+: dynamic factor K_v \[1\]', text)) == \
        n * len(study["meshes"])
    for kind in ("order cuts", "waterfall"):
        assert len(re.findall(rf'alt="Bearing \w+[^"]*: {kind}, [^"]*noise floor', text)) == \
            n * len(study["bearings"])
    assert text.count("RMS of the dynamic load (0 Hz mean excluded)") == 2 * n  # alt, caption
    assert f"<h3>Differences against {first} [dB]</h3>" in text
    assert len(re.findall(r'alt="Bearing \w+ F\w: level difference', text)) == \
        len(study["report"]["components"])
