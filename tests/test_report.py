"""The report of the small study: content, self-contained images, and a headless-browser
rendering (Chromium from the system's packages, installed by .ci/run)."""

from __future__ import annotations

import base64
import html.parser
import json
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


def _rendered(small_run, tmp_path) -> str:
    """The report's DOM as headless Chromium renders it (``--dump-dom``)."""
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        pytest.skip("chromium is not installed (.ci/run installs it from Debian's packages)")
    result = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         f"--user-data-dir={tmp_path / 'profile'}", "--dump-dom",
         (small_run / "results/report/index.html").as_uri()],
        capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]
    return re.sub(r'src="data:[^"]*"', "", result.stdout)


def _rows(table_html: str) -> list[list[str]]:
    return [re.findall(r"<td[^>]*>([^<]*)</td>", r) for r in table_html.split("<tr>")[2:]]


def test_rendered_findings_match_the_result_files(small_run, tmp_path):
    """Second method, in the rendered page (issue #14 item 7): Chromium's DOM of the report
    opens with the findings, whose first row is the largest dynamic force line (Fx, Fy, Fz;
    0 Hz mean excluded, lines below report.noise_floor of their bearing's force vector left
    out) over every case, torque, block and speed of the result files, recomputed here from
    the spectra and response files with pipeline.signal.floor (level to the table's 4
    digits, and its case, bearing, component, order, speed and torque); and no row of a
    findings or dominant-line table in the rendered page shows a line below the floor."""
    import numpy as np

    from pipeline.io import read_dataset
    from pipeline.signal.floor import bearing_load_above_floor
    from pipeline.stages.report import read_spectra

    dom = _rendered(small_run, tmp_path)
    assert dom.index('id="findings"') < dom.index('id="view"') < dom.index('id="case-')
    study = yaml.safe_load((small_run / "study.yaml").read_text())
    floor = float(read_dataset(small_run / "results/report/findings.nc").attrs["noise_floor"])
    best, peaks = None, {}
    for case in study["cases"]:
        for torque in (format_torque(t) for t in study["operating"]["torques"]):
            for block in (b["name"] for b in study["operating"]["speeds_rpm"]):
                ds = read_spectra(small_run, case, torque, block)
                labels = np.array([str(v) for v in ds["order_label"].values])
                comps = [str(c) for c in ds["component"].values]
                for bearing in ds["bearing"].values:
                    loads = ds["bearing_load"].sel(bearing=bearing).transpose(
                        "speed", "component", "line").values
                    above = bearing_load_above_floor(loads, comps, labels != "mean", floor)
                    mag = np.where(above, np.abs(loads), 0.0)
                    for k, speed in enumerate(ds["speed"].values):
                        peaks[(case, torque, float(speed), str(bearing))] = mag[k]
                        for c in (comps.index(x) for x in ("Fx", "Fy", "Fz")):
                            j = int(np.argmax(mag[k, c]))
                            if best is None or mag[k, c, j] > best[0]:
                                best = (mag[k, c, j], case, str(bearing), comps[c], labels[j],
                                        float(speed), torque)
    table = dom.split('id="findings"', 1)[1].split("</table>", 1)[0]
    rows = _rows(table)
    first = rows[0]
    assert first[1:5] == [best[1], best[2], best[3], best[4]]
    assert float(first[5]) == pytest.approx(best[5], abs=0.5)
    assert first[6] == best[6]
    assert first[8] == f"{best[0]:.4g}"
    for row in rows:                     # every finding is a line above the floor
        assert float(row[8]) > 0.0
    checked = 0
    for section in dom.split('id="case-')[1:]:
        case = section.split('"', 1)[0]
        for part in section.split("<h3>Bearing-load spectra at ")[1:]:
            speed, torque = re.match(r"([0-9.]+) rpm \(T = ([0-9.]+) N·m\)", part).groups()
            table = part.split("<h3>Dominant lines at", 1)[1].split("</table>", 1)[0]
            for row in _rows(table):
                bearing, comp, mag = row[0], row[1], float(row[5])
                key = next(k for k in peaks if k[0] == case and k[1] == torque
                           and abs(k[2] - float(speed)) < 0.5 and k[3] == bearing)
                force = peaks[key][:3]   # Fx, Fy, Fz above the floor
                assert mag >= floor * force.max() * (1 - 1e-3), (case, bearing, comp, row)
                checked += 1
    assert checked > 0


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
    components = study["report"]["components"]
    checked_empty = 0
    for case, section in _case_sections(page, study["cases"]).items():
        # the spectra point the report chose (report.speeds_rpm, report.torques: by default
        # the worst finding's speed and torque)
        speed, top = re.search(r"<h3>Bearing-load spectra at ([0-9.]+) rpm \(T = ([0-9.]+) "
                               r"N·m\)</h3>", section).groups()
        table = section.split(f"<h3>Dominant lines at {speed} rpm</h3>", 1)[1].split(
            "</table>")[0]
        rows = [re.findall(r"<td[^>]*>([^<]*)</td>", r) for r in table.split("<tr>")[2:]]
        got = {(r[0], r[1], r[3], r[5]) for r in rows}
        ds = read_spectra(small_run, case, top, "nominal")
        s = int(np.argmin(np.abs(ds["speed"].values - float(speed))))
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
    and waterfalls of every bearing, the RMS map of the dynamic part of every bearing, and the
    comparison its dB differences against the first case (the default reference) at every
    bearing; every new figure's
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
    # one torque × speed map per bearing (report.bearings: all), alt text and caption each
    assert text.count("RMS of the dynamic load (0 Hz mean excluded)") == \
        2 * n * len(study["bearings"])
    assert f"<h3>Differences against {first} [dB]</h3>" in text
    assert len(re.findall(r'alt="Bearing \w+ F\w: level difference', text)) == \
        len(study["report"]["components"]) * len(study["bearings"])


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
        assert sum(t.startswith("Bearing B6: magnitude [N] and phase") for t in captions) == 1
        assert "Reconstructed load histories over one common period at 6000 rpm" in captions
        cuts = {t.split(",")[0] for t in captions if "order cuts" in t or "waterfall" in t}
        assert {c.split()[1] for c in cuts} == {"B1", "B6"}
        assert not any("over torque [N·m] and speed" in t for t in captions)
    notes = " ".join(t for s, tag, t in items if s == "view" and tag == "p")
    assert ("case optimal: report.speeds_rpm 5990 rpm is not a computed speed; shown at the "
            "nearest computed speed 6000 rpm (block nominal)") in notes
    comparison = [(tag, t) for s, tag, t in items if s == "comparison"]
    assert comparison[0] == ("h2", "Case comparison (reference: case optimal)")
    assert ("h3", "T = 500 N·m, 6000 rpm") in comparison
    assert [t.split(",")[0] for tag, t in comparison if tag == "figcaption"
            and "overlaid" in t] == ["Bearing B6 Fz: spectra of the cases overlaid",
                                     "Bearing B1 Fz: spectra of the cases overlaid"]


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
        maps = {t.split()[1] for t in captions if "over torque [N·m] and speed" in t}
        assert maps == set(study["bearings"])
    overlaid = {t.split()[1] for s, tag, t in items if s == "comparison" and "overlaid" in t}
    assert overlaid == set(study["bearings"])
