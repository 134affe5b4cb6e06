"""Stage ``findings``: the worst bearing-load lines of the whole study and the modes that make
them so (``results/report/findings.nc``, ``findings.csv``, ``findings_bearings.csv``).

Ranking (docs/report.md §2). Every signal (case, torque, speed, bearing, force component
Fx Fy Fz: moments in N·m do not rank against forces) contributes its dynamic lines (0 Hz
mean excluded) above the noise floor ``report.noise_floor`` (:mod:`pipeline.signal.floor`:
relative to the largest dynamic line of the bearing's force vector at that speed). For each
(case, bearing, component, order label) its peak magnitude over every speed, torque and speed
block is taken;
those peaks are ranked by magnitude and the first ``report.findings`` are the findings. Each
finding carries its case, torque [N·m], speed [rpm], bearing, component, order label (ASCII,
as the export writes it), frequency [Hz], level |X| [N or N·m] and 20 log10(|X|/√2 / 1 N)
[dB] (the spectra's level convention), and what drives it:

* the dominant mode: the response block's own solve is rerun at the finding's speed
  (:func:`pipeline.stages.response.response_setup`, the block's modal basis and excitation,
  read from the response file's provenance), and the line is decomposed on the modes
  (:mod:`pipeline.dynamics.participation`); the mode of largest in-phase share s_j, with its
  label, mean natural frequency and mesh energy ratio ρ from the modes file and its modal
  damping ratio ζ_j of the basis;
* whether it is a critical crossing: the line is the h-th harmonic of mesh m (no sideband) and
  the modes file's critical-speed table has a row of mesh m, harmonic h and the dominant mode
  within one speed step (the largest spacing of the block's speeds around the finding's speed)
  of the finding's speed.

Per case, bearing and component (all six) the overall dynamic level, the RMS over the dynamic lines
above the floor √(Σ_n |X_n|²/2), is given at its maximum over speed and torque, with where.

Command line (what the Snakemake rule runs)::

    python -m pipeline.stages.findings --slice JSON --results . --output results/report/findings.nc
        --csv results/report/findings.csv --bearings-csv results/report/findings_bearings.csv
"""

from __future__ import annotations

import csv
import io
import json
import logging
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from pipeline import registry
from pipeline.canonical import number_label
from pipeline.cli import run_main, run_stage, stage_parser
from pipeline.dynamics.model import output_stack
from pipeline.dynamics.participation import (
    LineParticipation,
    generalized_mesh_force,
    line_participation,
)
from pipeline.dynamics.receptances import modal_damping
from pipeline.io import read_dataset, read_model_and_basis
from pipeline.paths import PATTERNS
from pipeline.signal.floor import bearing_load_above_floor
from pipeline.signal.lines import ascii_label, level_db
from pipeline.signal.spectra_file import read_spectra
from pipeline.stages.response import response_setup

LOG = logging.getLogger("pipeline.stages.findings")

#: the components the findings rank: the forces, in N (moments, in N·m, are not comparable
#: with them; their overall levels are in the bearings table)
RANKED = ("Fx", "Fy", "Fz")

__all__ = ["Peak", "compute_findings", "csv_tables", "line_peaks", "main"]

#: columns of ``findings.csv`` (name, dataset variable)
FINDING_COLUMNS = (
    ("case", "finding_case"), ("torque_Nm", "finding_torque"), ("speed_rpm", "finding_speed"),
    ("bearing", "finding_bearing"), ("component", "finding_component"),
    ("order_label", "finding_order_label"), ("frequency_Hz", "finding_frequency"),
    ("level", "finding_level"), ("level_dB", "finding_level_db"),
    ("mode", "finding_mode"), ("mode_label", "finding_mode_label"),
    ("mode_frequency_Hz", "finding_mode_frequency"),
    ("mode_rho", "finding_mode_mesh_energy_ratio"), ("mode_zeta", "finding_mode_damping_ratio"),
    ("mode_share", "finding_mode_share"), ("residual_share", "finding_residual_share"),
    ("critical", "finding_critical"), ("critical_speed_rpm", "finding_critical_speed"),
)
#: columns of ``findings_bearings.csv``
OVERALL_COLUMNS = (
    ("case", "overall_case"), ("bearing", "overall_bearing"),
    ("component", "overall_component"), ("rms", "overall_rms"),
    ("level_dB", "overall_level_db"), ("torque_Nm", "overall_torque"),
    ("speed_rpm", "overall_speed"),
)


@dataclass(frozen=True)
class Peak:
    """The peak over speed, torque and block of one (case, bearing, component, order label).

    magnitude : |X| [N or N·m]; frequency [Hz]; speed [rpm]; torque : the torque label;
    block : the speed block; speed_index : index of the speed in the block; line : merged
    line index of the block's spectra
    """

    case: str
    bearing: str
    component: str
    label: str
    magnitude: float
    frequency: float
    speed: float
    torque: str
    block: str
    speed_index: int
    line: int


def _files(results: Path, case: str, torque: str, block: str) -> dict[str, Path]:
    where = {"case": case, "torque": torque, "block": block}
    return {k: results / PATTERNS[k].format(**where) for k in ("spectra", "response")}


def line_peaks(spectra: xr.Dataset, case: str, torque: str, block: str,
               rel: float) -> tuple[list[Peak], dict]:
    """Peaks of one block's spectra (merged lines restored): for each (bearing, force
    component :data:`RANKED`, label) the largest dynamic line above the floor, and per
    (bearing, component) of all six the largest overall dynamic RMS (value, speed) over the
    block."""
    components = list(registry.COMPONENTS)
    loads = spectra["bearing_load"].transpose("speed", "bearing", "component", "line")
    loads = loads.sel(component=components).values
    labels = [ascii_label(str(v)) for v in spectra["order_label"].values]
    dynamic = np.array([v != "mean" for v in labels])
    keep = bearing_load_above_floor(loads, components, dynamic, rel)
    mag = np.where(keep, np.abs(np.nan_to_num(loads)), 0.0)
    freq = spectra["frequency"].transpose("speed", "line").values
    speeds = spectra["speed"].values
    bearings = [str(b) for b in spectra["bearing"].values]
    peaks = []
    for b, bearing in enumerate(bearings):
        for c, component in enumerate(RANKED):
            for n in np.flatnonzero(keep[:, b, c].any(axis=0)):
                s = int(np.argmax(mag[:, b, c, n]))
                peaks.append(Peak(case, bearing, component, labels[n], float(mag[s, b, c, n]),
                                  float(freq[s, n]), float(speeds[s]), torque, block, s, int(n)))
    rms = np.sqrt(np.sum(mag**2 / 2.0, axis=-1))                      # (speed, bearing, comp)
    overall = {}
    for b, bearing in enumerate(bearings):
        for c, component in enumerate(components):
            s = int(np.argmax(rms[:, b, c]))   # no dynamic line at all: no speed
            overall[(bearing, component)] = (float(rms[s, b, c]),
                                             float(speeds[s]) if rms[s, b, c] > 0 else np.nan)
    return peaks, overall


def _worst(peaks: list[Peak]) -> dict:
    """The largest :class:`Peak` of every (case, bearing, component, label)."""
    best: dict = {}
    for p in peaks:
        key = (p.case, p.bearing, p.component, p.label)
        if key not in best or p.magnitude > best[key].magnitude:
            best[key] = p
    return best


@dataclass(frozen=True, eq=False)
class _Solved:
    """One block's solve set-up and its rerun at a speed (cached per speed)."""

    setup: object
    runs: dict


def participation_at(solved: _Solved, speed_index: int, members: np.ndarray,
                     row: int) -> LineParticipation:
    """Modal participation (:func:`pipeline.dynamics.participation.line_participation`) of the
    output row ``row`` (bearing · 6 + component) at the merged line made of the response lines
    ``members`` at speed ``speed_index`` of the block: the rerun solve's lines, decomposed
    line by line and summed (the members share one frequency)."""
    setup = solved.setup
    if speed_index not in solved.runs:
        solved.runs[speed_index] = setup.solve(np.array([speed_index]))
    resp = solved.runs[speed_index]
    a, b = output_stack(setup.outputs, setup.matrices.mass.shape[0])
    a, b = a[[row]], b[[row]] if b.nnz else None
    speeds = {k: float(v[speed_index]) for k, v in setup.shaft_speeds.items()}
    cm = modal_damping(setup.basis, speeds)
    kbar = np.asarray(setup.matrices.mesh_stiffness, float)
    damping = np.array([float(me.damping) for me in setup.meshes])
    parts = []
    for line in members:
        omega = 2.0 * np.pi * float(resp.frequencies[0, line])
        g = generalized_mesh_force(kbar, damping, omega, resp.dte[0, :, line],
                                   resp.mesh_force[0, :, line])
        y = resp.outputs["bearings"][0, [row], line]
        parts.append(line_participation(setup.basis, a, b, omega, g, cm, y))
    return LineParticipation(parts[0].omega, sum(p.modal for p in parts),
                             sum(p.contributions for p in parts), sum(p.residual for p in parts),
                             sum(p.line for p in parts))


def _line_mesh(spectra: xr.Dataset, line: int) -> tuple[int, int]:
    """(mesh index, harmonic h) when the merged line is the h-th harmonic of one mesh with no
    shaft order, else (−1, 0)."""
    orders = np.rint(spectra["mesh_order"].values[line]).astype(int)
    shaft = (np.rint(spectra["shaft_order"].values[line]).astype(int)
             if "shaft_order" in spectra else np.zeros(0, int))
    nonzero = np.flatnonzero(orders)
    if nonzero.size == 1 and not np.any(shaft) and orders[nonzero[0]] > 0:
        return int(nonzero[0]), int(orders[nonzero[0]])
    return -1, 0


def speed_step(speeds: np.ndarray, index: int) -> float:
    """The larger spacing of ``speeds`` [rpm] on either side of ``speeds[index]`` (0 for one
    speed)."""
    s = np.sort(np.asarray(speeds, float))
    i = int(np.searchsorted(s, speeds[index]))
    gaps = [s[i] - s[i - 1]] if i > 0 else []
    gaps += [s[i + 1] - s[i]] if i + 1 < s.size else []
    return float(max(gaps, default=0.0))


def critical_row(modes: xr.Dataset, mesh: str, harmonic: int, mode: int, speed: float,
                 step: float) -> int:
    """Index of the critical-speed row of ``mesh``, ``harmonic`` and mean mode ``mode`` within
    ``step`` [rpm] of ``speed`` (the nearest), or −1."""
    if modes.sizes.get("critical", 0) == 0 or harmonic <= 0 or mode < 0:
        return -1
    ok = ((modes["critical_mesh"].values.astype(str) == mesh)
          & (modes["critical_harmonic"].values == harmonic)
          & (modes["critical_mode"].values == mode))
    gap = np.abs(modes["critical_speed"].values - speed)
    ok &= gap <= step * (1 + 1e-12)
    return int(np.flatnonzero(ok)[np.argmin(gap[ok])]) if ok.any() else -1


def compute_findings(piece: dict, results: str | Path) -> xr.Dataset:
    """The findings of a study (:func:`pipeline.study.slices.findings_slice`) from the
    result files under ``results`` (module docstring)."""
    results = Path(results)
    rel = float(piece["noise_floor"])
    peaks, overall, spectra_of = [], {}, {}
    for case in piece["cases"]:
        for torque in case["torques"]:
            for block in case["blocks"]:
                files = _files(results, case["name"], torque, block)
                spectra = read_spectra(files["spectra"], files["response"])
                spectra_of[(case["name"], torque, block)] = spectra
                found, levels = line_peaks(spectra, case["name"], torque, block, rel)
                peaks += found
                for (bearing, comp), (value, speed) in levels.items():
                    key = (case["name"], bearing, comp)
                    if key not in overall or value > overall[key][0]:
                        overall[key] = (value, speed, torque)
    ranked = sorted(_worst(peaks).values(), key=lambda p: -p.magnitude)[: int(piece["findings"])]
    LOG.info("%d line peaks above the floor %g; %d findings", len(_worst(peaks)), rel,
             len(ranked))
    cache: dict = {}
    rows = [_finding_row(p, spectra_of[(p.case, p.torque, p.block)], results, cache)
            for p in ranked]
    return findings_dataset(rows, overall, rel)


def _finding_row(p: Peak, spectra: xr.Dataset, results: Path, cache: dict) -> dict:
    """One finding: the peak, its dominant mode and its critical crossing (``cache``: the
    :class:`_Solved` set-ups of the blocks, by (case, torque label, block))."""
    where = {"case": p.case, "torque": p.torque}
    key = (p.case, p.torque, p.block)
    if key not in cache:   # the block's own slice, from its response file's provenance
        response = read_dataset(results / PATTERNS["response"].format(**where, block=p.block),
                                stage="response")
        cache[key] = _Solved(response_setup(json.loads(response.attrs["config_slice"]),
                                            *read_model_and_basis(
                                                results / PATTERNS["model"].format(**where),
                                                results / PATTERNS["basis"].format(**where),
                                                "response")), {})
    solved = cache[key]
    members = np.flatnonzero(spectra["merged_line"].values == p.line)
    bearings = [str(b) for b in spectra["bearing"].values]
    row = bearings.index(p.bearing) * 6 + list(registry.COMPONENTS).index(p.component)
    part = participation_at(solved, p.speed_index, members, row)
    line = complex(spectra["bearing_load"].sel(bearing=p.bearing, component=p.component)
                   .values[p.speed_index, p.line])
    deviation = abs(part.line[0] - line) / abs(line)
    closure = abs(part.closure[0]) / abs(line)
    if deviation > 1e-6 or closure > 1e-6:
        LOG.warning("finding %s %s %s at %g rpm: rerun deviates by %.3g, closure %.3g of the line",
                    p.bearing, p.component, p.label, p.speed, deviation, closure)
    mode = int(part.dominant()[0])
    share = float(part.shares()[0, mode]) if mode >= 0 else np.nan
    modes = read_dataset(results / PATTERNS["modes"].format(**where), stage="modes")
    known = 0 <= mode < modes.sizes["mode"]
    mesh_index, harmonic = _line_mesh(spectra, p.line)
    meshes = [str(m) for m in spectra["mesh"].values]
    if known:
        ratios = modes["mesh_energy_ratio"].transpose("mesh", "mode").values[:, mode]
        rho = float(ratios[mesh_index] if mesh_index >= 0 else ratios.max())
    crit = (critical_row(modes, meshes[mesh_index], harmonic, mode, p.speed,
                         speed_step(spectra["speed"].values, p.speed_index))
            if mesh_index >= 0 else -1)
    return {
        "finding_case": p.case, "finding_torque": float(p.torque),
        "finding_speed": p.speed, "finding_block": p.block, "finding_bearing": p.bearing,
        "finding_component": p.component, "finding_order_label": p.label,
        "finding_frequency": p.frequency, "finding_level": p.magnitude,
        "finding_level_db": float(level_db(p.magnitude, p.frequency)),
        "finding_mode": mode,
        "finding_mode_label": str(modes["mode_label"].values[mode]) if known else "",
        "finding_mode_frequency": float(solved.setup.basis.frequencies[mode]),
        "finding_mode_mesh_energy_ratio": rho if known else np.nan,
        "finding_mode_damping_ratio": float(solved.setup.basis.damping_ratios[mode]),
        "finding_mode_share": share,
        "finding_residual_share": float(part.residual_share()[0]),
        "finding_critical": int(crit >= 0),
        "finding_critical_row": crit,
        "finding_critical_speed": (float(modes["critical_speed"].values[crit]) if crit >= 0
                                   else np.nan),
        "finding_closure": closure, "finding_rerun_deviation": deviation,
    }

def findings_dataset(rows: list[dict], overall: dict, rel: float) -> xr.Dataset:
    """The findings (``finding``) and the overall dynamic level per case, bearing and
    component (``overall``) as a self-describing dataset (registry units and long names)."""
    names = [name for _, name in FINDING_COLUMNS] + ["finding_block", "finding_critical_row",
                                                     "finding_closure",
                                                     "finding_rerun_deviation"]
    data = {}
    for name in names:
        values = [r[name] for r in rows]
        if values and isinstance(values[0], str):
            arr = np.array(values, dtype=str)
        else:
            arr = np.array(values, dtype=np.int32 if name in ("finding_mode", "finding_critical",
                                                              "finding_critical_row")
                           else float)
        data[name] = ("finding", arr, registry.attrs(name))
    keys = sorted(overall)
    o_vals = {
        "overall_case": np.array([k[0] for k in keys], dtype=str),
        "overall_bearing": np.array([k[1] for k in keys], dtype=str),
        "overall_component": np.array([k[2] for k in keys], dtype=str),
        "overall_rms": np.array([overall[k][0] for k in keys], float),
        "overall_speed": np.array([overall[k][1] for k in keys], float),
        "overall_torque": np.array([float(overall[k][2]) if overall[k][0] > 0 else np.nan
                                    for k in keys], float),
    }
    with np.errstate(divide="ignore"):
        o_vals["overall_level_db"] = 20.0 * np.log10(o_vals["overall_rms"])
    for name, arr in o_vals.items():
        data[name] = ("overall", arr, registry.attrs(name))
    coords = {"finding": ("finding", np.arange(len(rows), dtype=np.int32),
                          registry.attrs("finding")),
              "overall": ("overall", np.arange(len(keys), dtype=np.int32),
                          registry.attrs("overall"))}
    attrs = {"noise_floor": rel,
             "level_convention": "L = 20 log10(X_rms / X_ref) dB, X_rms = |X|/sqrt(2); X_ref = "
                                 "1 N for forces, 1 N*m for moments; dynamic lines only (the "
                                 "0 Hz mean excluded), lines below the noise floor left out",
             "ranking": "peak over speed, torque and speed block of each (case, bearing, "
                        "component, order label), ranked by magnitude (docs/report.md)"}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _text(value) -> str:
    if isinstance(value, str):
        return value
    v = float(value)
    return "" if not np.isfinite(v) else number_label(v) if v == int(v) else f"{v:.6g}"


def csv_tables(ds: xr.Dataset) -> tuple[str, str]:
    """``findings.csv`` and ``findings_bearings.csv`` of a findings dataset (one header line;
    levels in N for Fx Fy Fz, N*m for Mx My Mz; empty cells for values that do not apply)."""
    out = []
    for columns, dim in ((FINDING_COLUMNS, "finding"), (OVERALL_COLUMNS, "overall")):
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow([c for c, _ in columns])
        for i in range(ds.sizes[dim]):
            writer.writerow([_text(ds[name].values[i]) for _, name in columns])
        out.append(buffer.getvalue())
    return out[0], out[1]


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point (see the module docstring)."""
    parser = stage_parser("pipeline.stages.findings", __doc__)
    parser.add_argument("--results", default=".", help="folder holding results/")
    parser.add_argument("--csv", required=True, help="findings table (CSV) to write")
    parser.add_argument("--bearings-csv", required=True,
                        help="overall dynamic level per bearing (CSV) to write")
    args = parser.parse_args(argv)
    ds = run_stage("findings", args, lambda piece: compute_findings(piece, args.results), LOG)
    for path, text in zip((args.csv, args.bearings_csv), csv_tables(ds), strict=True):
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_text(text, encoding="utf-8")
        LOG.info("wrote %s", path)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, "findings"))
