"""Stage ``report``: ``results/report/index.html``, one self-contained page for the study.

For each case: the study summary (components, torques, speed blocks, solver settings,
provenance), the STE and stiffness figures of every mesh, the drive-train figure, the
Campbell diagram and mesh energy ratios, the critical-speed table, bearing-load spectra and
time histories of the bearings chosen in ``report.bearings`` at the speeds and torques of
``report.speeds_rpm`` and ``report.torques`` (default: the worst finding's), order tracks over
speed with the critical speeds marked, speed × frequency maps, and torque × speed maps when
several torques are shown; then the comparison of the cases against ``report.reference_case``
(spectra and time histories overlaid, the paper's figures 12–17). What is shown, and every
substitution (a nearest computed speed), is chosen once by
:func:`pipeline.stages.report_view.select_view`. Figures are embedded as PNG data, so
the page reads offline and can be mailed as one file.

Gear-dynamics curves and honest plots (docs/report.md §5): per mesh the dynamic factor K_v,
the dynamic mesh force and the dynamic transmission error over speed per torque
(:func:`mesh_dynamics_section`), the dominant lines at the reference speed
(:func:`dominant_lines_section`), order cuts of every bearing and component with every
critical speed labelled by mode and order (:func:`order_cuts_section`), a waterfall of each
bearing (:func:`waterfall_section`), the torque × speed map of the RMS of the dynamic part
(0 Hz mean excluded), and the cases' level differences in dB against a reference case
(:func:`difference_section`). Lines below ``report.noise_floor`` (:mod:`pipeline.signal.floor`)
are absent from every figure, label and table.

Numerical diagnostics (:func:`diagnostics_section`, docs/solvers.md §7), a sub-section
closing "What the report shows": one table of the numerical guards (:mod:`pipeline.numerics`)
that tripped in the modes and response files of every case, torque and block, with the
Campbell tracking notes, or the single line "All guards clear.".

Command line (what the Snakemake rule runs)::

    python -m pipeline.stages.report --study JSON --results results
        --output results/report/index.html
"""

from __future__ import annotations

import argparse
import base64
import html
import io
import json
import logging
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from pipeline import __version__, numerics  # noqa: E402
from pipeline.cli import configure_logging, run_main  # noqa: E402
from pipeline.gears.summary import summary_from_variables, summary_rows  # noqa: E402
from pipeline.io import read_dataset  # noqa: E402
from pipeline.paths import PATTERNS  # noqa: E402
from pipeline.plots import dynamics as dynamics_plots  # noqa: E402
from pipeline.plots import modes as mode_plots  # noqa: E402
from pipeline.plots import spectra as spectra_plots  # noqa: E402
from pipeline.signal import spectra_file  # noqa: E402
from pipeline.signal.lines import level_db  # noqa: E402
from pipeline.stages.report_view import (  # noqa: E402
    CaseView,
    ReportView,
    select_view,
    worst_findings,
)
from pipeline.study.speeds import speed_block  # noqa: E402

LOG = logging.getLogger("pipeline.stages.report")

CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;margin:0;color:#1d2733}
header{background:#1f3b57;color:#fff;padding:18px 32px}
header h1{margin:0;font-size:24px} header p{margin:4px 0 0;opacity:.85}
nav{padding:8px 32px;background:#eef2f6;position:sticky;top:0;z-index:2}
nav a{margin-right:16px;color:#1f3b57;text-decoration:none;font-weight:600}
main{padding:8px 32px 48px;max-width:1400px}
h2{border-bottom:2px solid #1f3b57;padding-bottom:4px;margin-top:40px}
h3{margin-top:28px;color:#1f3b57}
table{border-collapse:collapse;margin:8px 0 16px;font-size:13px}
th,td{border:1px solid #c9d3dd;padding:3px 8px;text-align:right}
th{background:#eef2f6} td.l,th.l{text-align:left}
figure{margin:10px 0 22px} figure img{max-width:100%;border:1px solid #dde3ea}
figcaption{font-size:13px;color:#4a5866;margin-top:4px}
.warn{background:#fff4e5;border-left:4px solid #e8a33d;padding:6px 12px}
.grid{display:grid;grid-template-columns:repeat(auto-fit,minmax(560px,1fr));gap:12px}
"""


def _png(fig) -> str:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    plt.close(fig)
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _figure(data: str, caption: str) -> str:
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def _file_figure(path: Path, caption: str) -> str:
    if not path.is_file():
        return f'<p class="warn">missing figure {html.escape(str(path))}</p>'
    return _figure(base64.b64encode(path.read_bytes()).decode("ascii"), caption)


def _table(header: list[str], rows: list[list], left: int = 1) -> str:
    head = "".join(f'<th class="{"l" if i < left else ""}">{html.escape(str(h))}</th>'
                   for i, h in enumerate(header))
    body = "".join("<tr>" + "".join(f'<td class="{"l" if i < left else ""}">{html.escape(str(v))}'
                                    "</td>" for i, v in enumerate(row)) + "</tr>" for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _safe(fn, *args, **kwargs) -> str:
    """A figure, or a visible note when it cannot be drawn (never a silent gap)."""
    try:
        return fn(*args, **kwargs)
    except Exception as exc:  # noqa: BLE001 - shown in the report and the log
        LOG.warning("figure %s failed: %s", getattr(fn, "__name__", fn), exc)
        return f'<p class="warn">figure not drawn: {html.escape(str(exc))}</p>'


def read_spectra(results: Path, case: str, torque: str, block: str) -> xr.Dataset:
    """The spectra-stage file of ``case``, ``torque`` (label) and ``block`` under ``results``
    with what the stage leaves out restored: the merged lines from the block's response file
    and the magnitudes, phases and levels
    (:func:`pipeline.signal.spectra_file.read_spectra`)."""
    where = {"case": case, "torque": torque, "block": block}
    return spectra_file.read_spectra(results / PATTERNS["spectra"].format(**where),
                                     results / PATTERNS["response"].format(**where))


def main_component(spectra, bearing: str, components: list[str]) -> str:
    """The component of ``components`` with the largest dynamic load line at ``bearing``."""
    mag = spectra["bearing_load_magnitude"].sel(bearing=bearing)
    dynamic = np.array([str(v) != "mean" for v in spectra["order_label"].values])
    peaks = [float(np.nan_to_num(mag.sel(component=c).values[..., dynamic]).max(initial=0.0))
             for c in components]
    return components[int(np.argmax(peaks))]


def case_section(case: dict, results: Path, view: CaseView) -> str:
    """HTML of one case; ``view`` chooses its spectra points, map torques, bearings and
    components (:mod:`pipeline.stages.report_view`)."""
    name = case["name"]
    cfg = case["config"]
    torques = case["torques"]
    top = torques[-1]
    blocks = cfg["operating"]["speeds_rpm"]
    out = [f'<h2 id="case-{name}">Case {html.escape(name)}</h2>']
    meshes = cfg["meshes"]
    summary = [
        ["shafts", len(cfg["shafts"])], ["gears", len(cfg["gears"])],
        ["bearings", ", ".join(cfg["bearings"])], ["meshes", ", ".join(
            f"{m} ({meshes[m]['excitation']['method']})" for m in meshes)],
        ["input torques [N·m]", ", ".join(torques)],
        ["speed blocks [rpm]", "; ".join(_block_text(b) for b in blocks)],
        ["solver", f"{cfg['solver']['method']} ({cfg['solver']['reduction']}), "
                   f"{cfg['solver']['harmonics']} harmonics per mesh, shaft orders (sidebands) "
                   f"up to {cfg['solver']['shaft_harmonics']}"],
        ["damping", ", ".join(f"{k} = {v}" for k, v in cfg["damping"].items())],
        ["config hash", case["hash"][:16]],
    ]
    out.append(_table(["item", "value"], summary, left=2))
    out.append(gear_section(name, list(meshes), torques, blocks, results))
    out.append("<h3>Static transmission error and mesh stiffness</h3><div class='grid'>")
    for mesh in meshes:
        path = results / PATTERNS["ste_figure"].format(case=name, mesh=mesh)
        out.append(_file_figure(path, f"Mesh {mesh}: loaded STE and mesh stiffness versus "
                                "pinion angle at every torque, load sharing, STE versus torque"))
    out.append("</div><h3>Drive-train model</h3>")
    out.append(_file_figure(results / PATTERNS["model_figure"].format(case=name),
                            "Assembled drive train in the housing frame: shafts, bearings, "
                            "gears, mesh points and force directions"))
    modes = read_dataset(results / PATTERNS["modes"].format(case=name, torque=top), stage="modes")
    sweep = (min(_block_speeds(b).min() for b in blocks),
             max(_block_speeds(b).max() for b in blocks))
    out.append(f"<h3>Modes and Campbell diagram (T = {top} N·m)</h3><div class='grid'>")
    out.append(_safe(lambda: _figure(_png(mode_plots.campbell_figure(
        modes, cfg["modal"]["harmonics"], sweep)), "Campbell diagram: natural frequencies over "
        "input speed, mesh harmonic lines h·fe (dashed) and critical crossings (circles, area "
        "∝ mesh energy ratio ρ); darker tracks carry ρ > 0.05")))
    out.append(_safe(lambda: _figure(_png(mode_plots.energy_ratio_figure(
        modes, sweep[1] * cfg["modal"]["harmonics"] * float(
            modes["mesh_frequency_per_rpm"].max()) * 1.5)),
        "Mesh strain-energy ratio ρ of each mode (modes up to 1.5 × the top harmonic line)")))
    out.append("</div>")
    out.append(_file_figure(results / PATTERNS["modes_figure"].format(case=name, torque=top),
                            "Mode shapes of the most critical modes (largest mesh energy ratio "
                            "among the crossings of the sweep) drawn on the drive train"))
    out.append("<h3>Critical speeds within the sweep</h3>")
    rows = []
    for i in range(min(12, modes.sizes.get("critical", 0))):
        rows.append([str(modes["critical_label"].values[i]), str(modes["critical_mesh"].values[i]),
                     int(modes["critical_harmonic"][i]),
                     f"{float(modes['critical_speed'][i]):.0f}",
                     f"{float(modes['critical_frequency'][i]):.1f}",
                     f"{float(modes['critical_mesh_energy_ratio'][i]):.3f}",
                     f"{float(modes['critical_damping_ratio'][i]):.3f}",
                     str(modes["critical_whirl"].values[i])])
    out.append(_table(["mode", "mesh", "h", "speed [rpm]", "frequency [Hz]", "ρ", "ζ", "whirl"],
                      rows, left=2) if rows else "<p>No crossing within the sweep.</p>")
    floor = float(cfg["report"]["noise_floor"])
    spectra_of = {t: {b["name"]: read_spectra(results, name, t, b["name"]) for b in blocks}
                  for t in view.point_torques}
    unstable = sorted({float(s) for sets in spectra_of.values() for ds in sets.values()
                       for s, ok in zip(ds["speed"].values, ds["stable"].values, strict=True)
                       if not ok})
    if unstable:
        out.append(f'<p class="warn">Parametrically unstable speeds (no steady state shown): '
                   f'{", ".join(f"{s:g}" for s in unstable)} rpm</p>')
    out.append(validity_section(name, torques, blocks, results))
    out.append(mesh_dynamics_section(name, list(meshes), torques, blocks, results))
    bearings = list(view.bearings)
    components = list(view.components)
    for point in view.points:
        ref, last = point.speed_rpm, spectra_of[point.torque][point.block]
        out.append(f"<h3>Bearing-load spectra at {ref:g} rpm (T = {point.torque} N·m)</h3>"
                   "<div class='grid'>")
        for bearing in bearings:
            out.append(_safe(lambda b=bearing, d=last, r=ref: _figure(_png(
                spectra_plots.spectrum_figure(d, r, b, components=components,
                                              noise_floor=floor)),
                f"Bearing {b}: magnitude [N] and phase [deg] of the load lines at {r:g} rpm, "
                "labelled in mesh orders (fe) and shaft orders (f_shaft: sidebands); "
                f"{_floor_note(floor)}")))
        out.append("</div>")
        out.append(dominant_lines_section(last, ref, bearings, components, floor))
        out.append(_safe(lambda d=last, r=ref: _figure(_png(spectra_plots.time_history_figure(
            d, r, bearings=bearings[: min(4, len(bearings))], components=components)),
            f"Reconstructed load histories over one common period at {r:g} rpm")))
    out.append("<h3>Sweep maps</h3><div class='grid'>")
    for torque in view.point_torques:
        sweep_sets = _joined_blocks(spectra_of[torque])
        first = next(iter(spectra_of[torque].values()))
        marks = spectra_plots.critical_marks(modes, [str(m) for m in first["mesh"].values],
                                             sweep)
        if len(view.point_torques) > 1:
            out.append(f"<h4>T = {html.escape(torque)} N·m</h4>")
        out.append(order_cuts_section(sweep_sets, bearings, components, marks, floor))
        out.append(waterfall_section(sweep_sets, bearings, components, floor))
    if len(view.map_torques) > 1:
        block = view.points[0].block
        by_torque = {float(t): read_spectra(results, name, t, block) for t in view.map_torques}
        for bearing in bearings:
            comp = main_component(by_torque[max(by_torque)], bearing, components)
            out.append(_safe(lambda b=bearing, c=comp: _figure(_png(
                spectra_plots.torque_speed_map_figure(by_torque, b, c, noise_floor=floor)),
                f"Bearing {b} {c}: RMS of the dynamic load (0 Hz mean excluded) over torque "
                f"[N·m] and speed [rpm] (block {block}), in dB re 1 {_unit(c)}; "
                f"{_floor_note(floor)}")))
    out.append("</div>")
    return "\n".join(out)


def _unit(component: str) -> str:
    return "N·m" if component.startswith("M") else "N"


def _floor_note(floor: float) -> str:
    return (f"noise floor {floor:g}: lines below {floor:g} of the largest dynamic line of the "
            "bearing's force or moment vector at the same speed are absent (not drawn, not "
            "labelled)")


def dominant_lines_section(spectra: xr.Dataset, speed: float, bearings: list[str],
                           components: list[str], floor: float, n_lines: int = 3) -> str:
    """Table of the ``n_lines`` largest dynamic lines of each bearing and component at the
    speed of ``spectra`` nearest ``speed`` [rpm]: order, frequency [Hz], peak amplitude |X|
    [N or N·m] and level [dB re 1 N or 1 N·m RMS]; lines below the noise floor ``floor``
    (:func:`pipeline.plots.spectra.above_floor_of`) are left out, and a component with none
    above it has no row."""
    s = int(np.argmin(np.abs(np.asarray(spectra["speed"].values, float) - speed)))
    at = float(spectra["speed"].values[s])
    if not bool(spectra["stable"].values[s]):
        return f'<p class="warn">Dominant lines: unstable at {at:g} rpm (no steady state)</p>'
    labels = [str(v) for v in spectra["order_label"].values]
    freq = np.asarray(spectra["frequency"].transpose("speed", "line").values[s], float)
    comps = [str(c) for c in spectra["component"].values]
    rows = []
    for bearing in bearings:
        data = spectra_plots.above_floor_of(spectra, bearing, floor)[s]
        lines = spectra["bearing_load"].sel(bearing=bearing).transpose(
            "speed", "component", "line").values[s]
        for comp in components:
            c = comps.index(comp)
            mag = np.where(data[c], np.abs(lines[c]), 0.0)
            for rank, j in enumerate([j for j in np.argsort(-mag) if mag[j] > 0][:n_lines]):
                rows.append([bearing, comp, rank + 1, labels[j], f"{freq[j]:.1f}",
                             f"{mag[j]:.4g}", f"{float(level_db(mag[j], freq[j])):.1f}"])
    return "\n".join([
        f"<h3>Dominant lines at {at:g} rpm</h3>",
        f"<p>The {n_lines} largest dynamic lines (0 Hz mean excluded) of each bearing and "
        f"component: peak amplitude |X| [N or N·m] and level [dB re 1 N or 1 N·m RMS]; "
        f"{_floor_note(floor)}, and a component with no line above the floor has no row.</p>",
        _table(["bearing", "comp.", "rank", "order", "frequency [Hz]", "|X|", "level [dB]"],
               rows, left=2) if rows else "<p>No line above the noise floor.</p>"])


def order_cuts_section(sweep_sets: dict, bearings: list[str], components: list[str],
                       marks: list, floor: float) -> str:
    """Order cuts (level of the largest orders over speed) of every bearing of ``bearings``,
    one panel per component of ``components``, with every critical speed of ``marks``
    ((speed [rpm], label): :func:`pipeline.plots.spectra.critical_marks`) dashed and
    labelled with its mode and order; lines below the noise floor ``floor`` absent."""
    named = "; ".join(f"{v:.0f} rpm: {text}" for v, text in marks) or "none within the sweep"
    out = ["<h3>Order cuts</h3>",
           f"<p>Critical speeds (dashed, labelled with the mode and the mesh order that "
           f"crosses it): {html.escape(named)}.</p>", "<div class='grid'>"]
    for block, ds in sweep_sets.items():
        for bearing in bearings:
            out.append(_safe(lambda b=bearing, d=ds, k=block: _figure(_png(
                spectra_plots.order_cuts_figure(d, b, components, criticals=marks,
                                                noise_floor=floor)),
                f"Bearing {b}, {', '.join(components)}, {k}: order cuts, level [dB re 1 N RMS] "
                f"of the largest orders over speed [rpm]; critical speeds dashed and labelled "
                f"(mode, order); unstable speeds shaded; {_floor_note(floor)}")))
    out.append("</div>")
    return "\n".join(out)


def waterfall_section(sweep_sets: dict, bearings: list[str], components: list[str],
                      floor: float) -> str:
    """Waterfall of every bearing of ``bearings`` over the whole sweep: the level of each line
    of its largest component (of ``components``) as colour over speed × frequency; lines below
    the noise floor ``floor`` absent."""
    out = ["<h3>Waterfalls</h3><div class='grid'>"]
    for block, ds in sweep_sets.items():
        for bearing in bearings:
            comp = main_component(ds, bearing, components)
            out.append(_safe(lambda b=bearing, d=ds, k=block, c=comp: _figure(_png(
                spectra_plots.campbell_map_figure(d, b, c, noise_floor=floor,
                                                  title="Waterfall")),
                f"Bearing {b} {c} (its largest component), {k}: waterfall, level of every "
                f"dynamic line [dB re 1 {_unit(c)} RMS] as colour over speed [rpm] and "
                f"frequency [Hz]; {_floor_note(floor)}")))
    out.append("</div>")
    return "\n".join(out)


def mesh_dynamics_section(name: str, meshes: list[str], torques: list[str],
                          blocks: list[dict], results: Path) -> str:
    """Gear-dynamics curves of each mesh over the sweep, one curve per torque of
    ``torques``: the dynamic factor K_v = max_t F(t)/W, the RMS of the dynamic mesh force and
    of the dynamic transmission error (:func:`pipeline.plots.dynamics.mesh_dynamics_figure`)."""
    sets = {}
    for torque in torques:
        joined = _joined_blocks({b["name"]: read_spectra(results, name, torque, b["name"])
                                 for b in blocks})
        sets[torque] = next(iter(joined.values())) if len(joined) == 1 else None
    out = ["<h3>Dynamic factor, dynamic mesh force and dynamic transmission error</h3>",
           "<p>K_v = max over one common period of the total mesh force F(t) (static + dynamic "
           "lines of the response file) / the static mesh force W (its 0 Hz line); 1 = no "
           "fluctuation. RMS of the dynamic part: √(Σ_{f>0} |X|²/2), the 0 Hz mean "
           "excluded.</p>"]
    if any(v is None for v in sets.values()):
        return "\n".join(out + ['<p class="warn">speed blocks with different lines: mesh '
                                 "curves not joined over the sweep</p>"])
    out.append("<div class='grid'>")
    for mesh in meshes:
        out.append(_safe(lambda m=mesh: _figure(_png(dynamics_plots.mesh_dynamics_figure(
            sets, m)), f"Mesh {m}: dynamic factor K_v [1], RMS of the dynamic mesh force [N] "
            f"and of the dynamic transmission error [µm] over speed [rpm], one curve per "
            "input torque [N·m]; unstable speeds shaded")))
    out.append("</div>")
    return "\n".join(out)


def difference_section(sets: dict, reference: str, bearing: str, components: list[str],
                       speed: float, floor: float) -> str:
    """Level differences of every case of ``sets`` (name → spectra) against the case
    ``reference``, at ``bearing`` for each component of ``components``: ΔL = 20 log10(|X| /
    |X_ref|) [dB] of the reference's largest orders at ``speed`` [rpm] and of the dynamic RMS
    over speed (:func:`pipeline.plots.dynamics.level_difference_figure`)."""
    if reference not in sets:
        return f'<p class="warn">reference case {html.escape(reference)} has no spectra</p>'
    out = [f"<h3>Differences against {html.escape(reference)} [dB]</h3><div class='grid'>"]
    for component in components:
        out.append(_safe(lambda c=component: _figure(_png(
            dynamics_plots.level_difference_figure(sets, reference, bearing, c, speed,
                                                   noise_floor=floor)),
            f"Bearing {bearing} {c}: level difference ΔL = 20 log10(|X|/|X_ref|) [dB] of each "
            f"case against {reference}, of the reference's largest orders at {speed:g} rpm "
            "(top; a cross instead of a bar: absent in either case) and of the RMS of the "
            f"dynamic part over speed [rpm] (bottom); {_floor_note(floor)}")))
    out.append("</div>")
    return "\n".join(out)


def gear_section(name: str, meshes: list[str], torques: list[str], blocks: list[dict],
                 results: Path) -> str:
    """Gears and meshes of a case, one block per mesh: the gear and mesh summary the ste stage
    wrote (:mod:`pipeline.gears.summary`: diameters, centre distance, contact ratios, bevel
    cone data; the same rows as the ste log), the mesh frequency per input rpm (modes file)
    and, per torque, the mean mesh stiffness, its peak-to-peak and the STE peak-to-peak
    (stiffness files)."""
    top = torques[-1]
    modes = read_dataset(results / PATTERNS["modes"].format(case=name, torque=top), stage="modes")
    top_speed = max(float(_block_speeds(b).max()) for b in blocks)
    out = ["<h3>Gears and meshes</h3>"]
    for mesh in meshes:
        ste = read_dataset(results / PATTERNS["ste"].format(case=name, mesh=mesh, torque=top),
                           stage="ste")
        kind = str(ste.attrs.get("gear_kind", ""))
        out.append(f"<h4>Mesh {html.escape(mesh)} ({html.escape(kind)})</h4>")
        if "gear" in ste.coords:
            names = tuple(str(v) for v in ste["gear"].values)
            values = {k: ste[k].values for k in ste.data_vars if ste[k].dims in ((), ("gear",))}
            gear_rows, pair_rows = summary_rows(summary_from_variables(kind, names, values))
            out.append("<div class='grid'><div>" + _table(["quantity", *names], gear_rows)
                       + "</div><div>" + _table(["quantity", "value"], pair_rows, left=2)
                       + "</div></div>")
        else:
            out.append('<p class="warn">no gear summary in the ste file (the gears do not make '
                       "a pair the analytic model accepts; see the ste log)</p>")
        per_rpm = float(modes["mesh_frequency_per_rpm"].sel(mesh=mesh))
        out.append(f"<p>Mesh frequency fe = {per_rpm:.6g} Hz per input rpm ({per_rpm * 1e3:.5g} "
                   f"Hz at 1000 rpm, {per_rpm * top_speed:.5g} Hz at the sweep's top speed "
                   f"{top_speed:g} rpm).</p>")
        rows = []
        for torque in torques:
            k = read_dataset(results / PATTERNS["stiffness"].format(case=name, mesh=mesh,
                                                                   torque=torque),
                             stage="stiffness")
            driver = float(k["normal_load"]) * float(k["measuring_radius"])
            rows.append([torque, f"{driver:.5g}", f"{float(k['mean_mesh_stiffness']):.5g}",
                         f"{float(k['mesh_stiffness_peak_to_peak']):.4g}",
                         f"{1e6 * float(k['ste_peak_to_peak']):.4g}",
                         f"{1e6 * float(k['mean_ste']):.4g}"])
        out.append(_table(["input torque [N·m]", "driver torque [N·m]",
                           "mean mesh stiffness [N/m]", "stiffness peak-to-peak [N/m]",
                           "STE peak-to-peak [µm]", "mean STE [µm]"], rows))
    return "\n".join(out)


def validity_section(name: str, torques: list[str], blocks: list[dict], results: Path) -> str:
    """Where the linear steady state holds: per torque and mesh, the parametric stability
    decision and margin, and the contact-loss margin min F(t)/W over the sweep."""
    rows, losses = [], []
    for torque in torques:
        sets = [read_spectra(results, name, torque, b["name"]) for b in blocks]
        speeds = np.concatenate([ds["speed"].values for ds in sets])
        stable = np.concatenate([ds["stable"].values for ds in sets]).astype(bool)
        margin = (np.concatenate([ds["stability_margin"].values for ds in sets])
                  if all("stability_margin" in ds for ds in sets) else None)
        meshes = [str(m) for m in sets[0]["mesh"].values]
        for m, mesh in enumerate(meshes):
            row = [torque, mesh, f"{int(stable.sum())} of {stable.size}",
                   f"{np.nanmax(margin):.4g}" if margin is not None else "—"]
            if all("contact_margin" in ds for ds in sets):
                cm = np.concatenate([ds["contact_margin"].values[:, m] for ds in sets])
                ok = stable & np.isfinite(cm)
                if ok.any():
                    worst = int(np.flatnonzero(ok)[np.argmin(cm[ok])])
                    row += [f"{cm[worst]:.3f}", f"{speeds[worst]:g}"]
                    lost = speeds[ok & (cm <= 0)]
                    if lost.size:
                        losses.append(f"{mesh} at {torque} N·m: {', '.join(f'{v:g}' for v in lost)}"
                                      " rpm")
                else:
                    row += ["—", "—"]
            else:
                row += ["—", "—"]
            rows.append(row)
    out = ["<h3>Validity of the linear steady state</h3>",
           "<p>Stable speeds: parametric stability decided at every speed; margin: the largest "
           "Floquet growth rate max Re(s)/(2π fe₁) over the sweep (negative: free vibrations "
           "decay; positive: parametrically unstable). Contact margin: the smallest min F(t)/W "
           "of the dynamic mesh force over a period within the "
           "sweep (1 = no fluctuation, 0 = the teeth separate and the linear model no longer "
           "holds). Bearing loads are blocked forces on a rigid housing.</p>",
           _table(["torque [N·m]", "mesh", "stable speeds", "stability margin",
                   "contact margin", "at [rpm]"], rows, left=2)]
    if losses:
        out.append('<p class="warn">Contact loss (linear mesh model not valid): '
                   + html.escape("; ".join(losses)) + "</p>")
    return "\n".join(out)


def _joined_blocks(spectra: dict) -> dict:
    """The speed blocks of a torque joined into one sweep (same lines), or kept apart."""
    if len(spectra) > 1:
        try:
            joined = xr.concat(list(spectra.values()), dim="speed", data_vars="minimal",
                               coords="minimal", compat="override", join="override")
            return {"all speed blocks": joined.sortby("speed")}
        except (ValueError, KeyError) as exc:
            LOG.info("speed blocks kept apart in the sweep figures: %s", exc)
    return {f"block {name}": ds for name, ds in spectra.items()}


def _block_speeds(block: dict) -> np.ndarray:
    return np.asarray(speed_block(block).speeds_rpm)


def _block_text(block: dict) -> str:
    s = _block_speeds(block)
    return f"{block['name']}: {s.min():g}–{s.max():g} ({s.size} speeds)"


def comparison_section(results: Path, view: ReportView, floor: float) -> str:
    """Cases overlaid, the reference case first, at the view's comparison points
    (:mod:`pipeline.stages.report_view`): spectra and time histories of its bearings and
    components, and their differences in dB against the reference case; lines below the
    noise floor ``floor`` absent."""
    if not view.comparisons:
        return ""
    out = [f'<h2 id="comparison">Case comparison (reference: case '
           f"{html.escape(view.reference_case)})</h2>"]
    for comparison in view.comparisons:
        ref, top = comparison.reference.speed_rpm, comparison.reference.torque
        sets = {}
        for name, point in comparison.points:
            path = results / PATTERNS["spectra"].format(case=name, torque=point.torque,
                                                        block=point.block)
            if path.is_file():
                sets[name] = read_spectra(results, name, point.torque, point.block)
        out += [f"<h3>T = {html.escape(top)} N·m, {ref:g} rpm</h3>", "<div class='grid'>"]
        for focus in view.comparison_bearings:
            for component in view.comparison_components:
                out.append(_safe(lambda c=component, b=focus, d=sets, r=ref: _figure(_png(
                    spectra_plots.overlay_figure(d, b, c, speed=r, noise_floor=floor)),
                    f"Bearing {b} {c}: spectra of the cases overlaid, |X| [{_unit(c)}] over "
                    f"frequency [Hz] (the paper's figures 15–17); {_floor_note(floor)}")))
                out.append(_safe(lambda c=component, b=focus, d=sets, r=ref: _figure(_png(
                    spectra_plots.time_history_overlay_figure(d, r, b, c)),
                    f"Bearing {b} {c}: load histories of the cases over one common period (the "
                    "paper's figures 12–13)")))
        out.append("</div>")
        for focus in view.comparison_bearings:
            out.append(difference_section(sets, view.reference_case, focus,
                                          list(view.comparison_components), ref, floor))
    return "\n".join(out)


def view_section(view: ReportView) -> str:
    """What the report shows (``report.*``, :mod:`pipeline.stages.report_view`) and every
    substitution made: a speed or torque shown instead of the one asked for."""
    rows = [[c.name, "; ".join(f"{p.speed_rpm:g} rpm at {p.torque} N·m ({p.block})"
                               for p in c.points), ", ".join(c.map_torques),
             ", ".join(c.bearings), ", ".join(c.components)] for c in view.cases]
    out = ['<h2 id="view">What the report shows</h2>',
           f"<p>Cases shown: {html.escape(', '.join(c.name for c in view.cases))}; reference "
           f"case of the comparison: {html.escape(view.reference_case)} (report.cases, "
           "report.reference_case, report.speeds_rpm, report.torques, report.bearings, "
           "report.components).</p>",
           _table(["case", "spectra at", "torque × speed maps [N·m]", "bearings", "components"],
                  rows, left=5)]
    if view.notes:
        out.append('<p class="warn">' + "<br>".join(html.escape(n) for n in view.notes)
                   + "</p>")
    return "\n".join(out)


def findings_section(results: Path) -> str:
    """The findings (``results/report/findings.nc``, :mod:`pipeline.stages.findings`): the
    worst dynamic lines of the study with their dominant mode and critical crossing, and the
    overall dynamic level of each bearing."""
    path = results / PATTERNS["findings"]
    if not path.is_file():
        return f'<p class="warn">missing findings {html.escape(str(path))}</p>'
    ds = read_dataset(path, stage="findings")

    def text(name: str, i: int, fmt: str = "{:.4g}") -> str:
        v = ds[name].values[i]
        return str(v) if isinstance(v, str) else "—" if not np.isfinite(v) else fmt.format(v)

    rows = [[str(i + 1), *(text(n, i) for n in ("finding_case", "finding_bearing",
                                                 "finding_component", "finding_order_label")),
             text("finding_speed", i, "{:.0f}"), text("finding_torque", i, "{:g}"),
             text("finding_frequency", i, "{:.1f}"), text("finding_level", i),
             text("finding_level_db", i, "{:.1f}"),
             f"{int(ds['finding_mode'].values[i])} {text('finding_mode_label', i)}",
             text("finding_mode_frequency", i, "{:.1f}"),
             text("finding_mode_mesh_energy_ratio", i, "{:.3f}"),
             text("finding_mode_damping_ratio", i, "{:.3f}"),
             text("finding_mode_share", i, "{:.2f}"),
             (f"yes ({text('finding_critical_speed', i, '{:.0f}')} rpm)"
              if ds["finding_critical"].values[i] else "no")]
            for i in range(ds.sizes["finding"])]
    worst = {}
    for i in range(ds.sizes["overall"]):
        key = (text("overall_case", i), text("overall_bearing", i))
        if key not in worst or ds["overall_rms"].values[i] > ds["overall_rms"].values[worst[key]]:
            worst[key] = i
    overall = [[*key, text("overall_component", i), text("overall_rms", i),
                text("overall_level_db", i, "{:.1f}"), text("overall_speed", i, "{:.0f}"),
                text("overall_torque", i, "{:g}")] for key, i in worst.items()]
    floor = float(ds.attrs["noise_floor"])
    return "\n".join([
        '<h2 id="findings">Findings</h2>',
        f"<p>The worst dynamic bearing-load lines of the study (0 Hz mean excluded; lines below "
        f"{floor:g} of the largest dynamic line of the same bearing force or moment left out): "
        "the peak over speed and torque of each case, bearing, component and order, ranked by "
        "level (dB re 1 N, RMS). Dominant mode: the mode of largest in-phase share of the line "
        "(modal participation at the peak); critical: a crossing of the critical-speed table "
        "(same mesh, harmonic and mode) within one speed step. Table: "
        "results/report/findings.csv.</p>",
        _table(["#", "case", "bearing", "comp.", "order", "speed [rpm]", "torque [N·m]",
                "frequency [Hz]", "level [N]", "level [dB]", "dominant mode",
                "mode frequency [Hz]", "ρ", "ζ", "share", "critical"], rows, left=5),
        "<h3>Overall dynamic level per bearing</h3>",
        "<p>RMS of the dynamic lines above the floor, at its maximum over speed and torque "
        "(the component of largest RMS; every component in "
        "results/report/findings_bearings.csv).</p>",
        _table(["case", "bearing", "component", "RMS [N]", "level [dB]", "speed [rpm]",
                "torque [N·m]"], overall, left=3)])


def diagnostics_section(cases: list[dict], results: Path) -> str:
    """"Numerical diagnostics": one table of the numerical guards that tripped
    (:mod:`pipeline.numerics`, docs/solvers.md §7), read from the ``guards_tripped`` and
    ``guard_<name>`` attributes of every case's modes file (per torque, with the model
    file's static guards) and response file (per torque and speed block), and the Campbell
    tracking notes; one line "All guards clear." when none tripped."""
    rows, notes = [], []
    for case in cases:
        name = case["name"]
        for torque in case["torques"]:
            files = [("—", results / PATTERNS["modes"].format(case=name, torque=torque))]
            files += [(b["name"], results / PATTERNS["response"].format(
                case=name, torque=torque, block=b["name"]))
                for b in case["config"]["operating"]["speeds_rpm"]]
            for block, path in files:
                if not path.is_file():
                    continue
                with xr.open_dataset(path, engine="netcdf4", auto_complex=True) as ds:
                    attrs = dict(ds.attrs)
                for guard, value, g in numerics.tripped(attrs):
                    rows.append([name, torque, block, g.stage, guard, f"{value:.4g}",
                                 g.threshold, g.action if not g.error else g.error])
                note = str(attrs.get("campbell_note", ""))
                if note:
                    notes.append(f"{name}, {torque} N·m: {note}")
    out = ['<h3 id="diagnostics">Numerical diagnostics</h3>']
    if not rows:
        out.append("<p>All guards clear.</p>")
    else:
        out.append("<p>Numerical guards that tripped (measure, threshold and action: "
                   "docs/solvers.md §7); the results are kept (warn) or blanked at the "
                   "speeds concerned (nan).</p>")
        out.append(_table(["case", "torque [N·m]", "block", "stage", "guard", "measure",
                           "threshold", "action"], rows, left=5))
    out += [f'<p class="warn">Campbell: {html.escape(n)}</p>' for n in notes]
    return "\n".join(out)


def build_report(study: dict, results: str | Path) -> str:
    """The whole HTML page of a study (see :func:`pipeline.workflow.report_study`);
    ``results`` is the folder that holds ``results/``."""
    results = Path(results)
    cases = study["cases"]
    path = results / PATTERNS["findings"]
    view = select_view(cases, worst_findings(read_dataset(path, stage="findings"))
                       if path.is_file() else ())
    by_name = {c["name"]: c for c in cases}
    shown = [by_name[c.name] for c in view.cases]
    nav = "".join(f'<a href="#case-{c["name"]}">{html.escape(c["name"])}</a>' for c in shown)
    if view.comparisons:
        nav += '<a href="#comparison">comparison</a>'
    body = [findings_section(results), view_section(view), diagnostics_section(cases, results)]
    body += [case_section(by_name[v.name], results, v) for v in view.cases]
    floor = float(shown[0]["config"]["report"]["noise_floor"]) if shown else 0.0
    body.append(comparison_section(results, view, floor))
    title = html.escape(study["name"])
    return (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{title} — "
            f"gearbox-noise report</title><style>{CSS}</style></head><body><header><h1>"
            f"{title}</h1><p>{html.escape(study['description'])}</p><p>gearbox-noise "
            f"{__version__} · cases: {', '.join(c['name'] for c in shown)}</p></header>"
            f"<nav>{nav}</nav><main>{''.join(body)}</main></body></html>")


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point (see the module docstring)."""
    parser = argparse.ArgumentParser(prog="python -m pipeline.stages.report", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--study", required=True, help="JSON summary of the study's cases")
    parser.add_argument("--results", default=".", help="folder holding results/")
    parser.add_argument("--code", default="", help="fingerprint of the stage's code")
    parser.add_argument("--output", required=True, help="HTML file to write")
    args = parser.parse_args(argv)
    configure_logging()
    page = build_report(json.loads(args.study), args.results)
    out = Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".tmp")
    tmp.write_text(page, encoding="utf-8")
    tmp.replace(out)
    LOG.info("wrote %s (%d kB)", out, len(page) // 1024)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, "report"))
