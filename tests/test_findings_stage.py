"""The findings stage on a small study through the stage functions: the worst lines against
the result files, the noise floor, the modal decomposition of each finding, the tables."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest
import xarray as xr

from pipeline.io import read_dataset, write_dataset
from pipeline.paths import PATTERNS
from pipeline.signal.line_spectra import compute_spectra
from pipeline.signal.spectra_file import read_spectra, spectra_file
from pipeline.stages.findings import compute_findings, critical_row, csv_tables, speed_step
from pipeline.stages.model import compute_model
from pipeline.stages.modes import compute_modes
from pipeline.stages.report import findings_section
from pipeline.stages.response import compute_response
from pipeline.stages.spectra import options_from_slice
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import (
    basis_slice,
    findings_slice,
    modes_slice,
    response_slice,
    spectra_slice,
    ste_slice,
)

from support import basis_of, small_study

CASE = "realistic"


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """The small study's case ``realistic`` at both torques, written as the workflow would."""
    root = tmp_path_factory.mktemp("findings")
    study = prepare_study(small_study(root), root)
    case = study.case(CASE)
    for label in case.torque_labels:
        where = {"case": CASE, "torque": label}
        stiffness = {m: compute_stiffness(compute_ste(ste_slice(case, m, label)))
                     for m in case.meshes}
        model = compute_model(case.config, stiffness, case.torque(label), case.name)
        basis = basis_of(case, label, model)
        write_dataset(model, root / PATTERNS["model"].format(**where), stage="model",
                      config_slice={})
        write_dataset(basis, root / PATTERNS["basis"].format(**where), stage="basis",
                      config_slice=basis_slice(case, label))
        write_dataset(compute_modes(modes_slice(case, label), model, basis),
                      root / PATTERNS["modes"].format(**where), stage="modes",
                      config_slice=modes_slice(case, label))
        for block in case.speed_blocks:
            files = {k: root / PATTERNS[k].format(**where, block=block.name)
                     for k in ("response", "spectra")}
            piece = response_slice(case, label, block.name)
            write_dataset(compute_response(piece, model, basis), files["response"],
                          stage="response", config_slice=piece)
            resp = read_dataset(files["response"])
            sp_piece = spectra_slice(case, label, block.name)
            write_dataset(spectra_file(compute_spectra(resp, **options_from_slice(sp_piece)),
                                       resp), files["spectra"], stage="spectra",
                          config_slice=sp_piece)
    piece = findings_slice([case])
    return root, piece, case


@pytest.fixture(scope="module")
def findings(results):
    root, piece, _ = results
    return compute_findings(piece, root)


def _dynamic_forces(root, case):
    """Every (torque, block) spectra: |X| (speed, bearing, Fx..Fz, line) of the dynamic lines,
    and the largest dynamic force line of each bearing at each speed (independent of
    pipeline.signal.floor)."""
    out = []
    for label in case.torque_labels:
        for block in case.speed_blocks:
            where = {"case": CASE, "torque": label, "block": block.name}
            ds = read_spectra(root / PATTERNS["spectra"].format(**where),
                              root / PATTERNS["response"].format(**where))
            mag = np.abs(np.nan_to_num(ds["bearing_load"].sel(component=["Fx", "Fy", "Fz"])
                                       .transpose("speed", "bearing", "component", "line")
                                       .values))
            dynamic = np.array([str(v) != "mean" for v in ds["order_label"].values])
            mag = mag[..., dynamic]
            out.append((label, ds, mag, mag.max(axis=(2, 3))))
    return out


def test_worst_line_is_the_largest_dynamic_line_of_the_files(results, findings):
    """Invariant (exact): finding 0 is the largest dynamic force line (0 Hz mean excluded) of
    every result file, the findings are ranked by level, one per (bearing, component, order),
    and each lies above the noise floor of its bearing's force vector."""
    root, piece, case = results
    sets = _dynamic_forces(root, case)
    largest = max(float(mag.max()) for _, _, mag, _ in sets)
    assert findings["finding_level"].values[0] == largest
    levels = findings["finding_level"].values
    assert findings.sizes["finding"] == piece["findings"] == 10
    assert np.all(np.diff(levels) <= 0)
    keys = {(b, c, o) for b, c, o in zip(findings["finding_bearing"].values,
                                         findings["finding_component"].values,
                                         findings["finding_order_label"].values, strict=True)}
    assert len(keys) == findings.sizes["finding"]
    for i in range(findings.sizes["finding"]):
        label = f"{findings['finding_torque'].values[i]:g}"
        _, ds, _, ref = next(s for s in sets if s[0] == label)
        s = int(np.flatnonzero(ds["speed"].values == findings["finding_speed"].values[i])[0])
        b = [str(v) for v in ds["bearing"].values].index(findings["finding_bearing"].values[i])
        assert levels[i] >= piece["noise_floor"] * ref[s, b]
    want_db = 20 * np.log10(levels / np.sqrt(2.0))
    np.testing.assert_allclose(findings["finding_level_db"].values, want_db, rtol=1e-12)


def test_findings_decompose_their_lines_on_the_modes(findings):
    """Invariant (1e-9): the rerun of each finding's speed reproduces the file's line, and the
    modal contributions plus the static residual equal it; the dominant mode is a mode of the
    modes file with its frequency, ρ and ζ, its share positive."""
    assert np.all(findings["finding_rerun_deviation"].values <= 1e-9)
    assert np.all(findings["finding_closure"].values <= 1e-9)
    assert np.all(findings["finding_mode"].values >= 0)
    assert np.all(findings["finding_mode_share"].values > 0)
    assert np.all(findings["finding_mode_frequency"].values > 0)
    assert np.all(np.isfinite(findings["finding_mode_mesh_energy_ratio"].values))
    assert all(str(v) for v in findings["finding_mode_label"].values)


def test_a_higher_floor_keeps_only_lines_above_it(results):
    """Invariant: with a floor of 0.5 every finding is at least half the largest dynamic force
    line of its bearing at its speed, and components whose lines are all below it have no
    overall level (RMS 0, no speed)."""
    root, piece, case = results
    found = compute_findings({**piece, "noise_floor": 0.5, "findings": 50}, root)
    sets = _dynamic_forces(root, case)
    for i in range(found.sizes["finding"]):
        label = f"{found['finding_torque'].values[i]:g}"
        _, ds, _, ref = next(s for s in sets if s[0] == label)
        s = int(np.flatnonzero(ds["speed"].values == found["finding_speed"].values[i])[0])
        b = [str(v) for v in ds["bearing"].values].index(found["finding_bearing"].values[i])
        assert found["finding_level"].values[i] >= 0.5 * ref[s, b]
    zero = found["overall_rms"].values == 0
    assert np.all(np.isnan(found["overall_speed"].values[zero]))


def test_tables_file_and_report_section(results, findings, tmp_path):
    """The dataset passes the registry check of write_dataset; the CSV has one row per finding
    with the dataset's values; the report's findings section lists every finding."""
    root, piece, _ = results
    path = write_dataset(findings, tmp_path / PATTERNS["findings"], stage="findings",
                         config_slice=piece)
    back = read_dataset(path)
    assert back["finding_level"].attrs["units"] == "N or N*m"
    text, bearings = csv_tables(back)
    rows = list(csv.DictReader(io.StringIO(text)))
    assert len(rows) == findings.sizes["finding"]
    assert float(rows[0]["level"]) == pytest.approx(float(findings["finding_level"][0]),
                                                    rel=1e-5)
    assert rows[0]["bearing"] == str(findings["finding_bearing"].values[0])
    assert len(list(csv.DictReader(io.StringIO(bearings)))) == findings.sizes["overall"]
    page = findings_section(tmp_path)
    assert page.startswith('<h2 id="findings">Findings</h2>')
    assert page.count("<tr>") == 1 + findings.sizes["finding"] + 1 + len(
        set(findings["overall_bearing"].values))


def test_critical_row_and_speed_step_closed_form():
    """Closed form: a crossing counts when mesh, harmonic and mode match within one step."""
    modes = xr.Dataset({"critical_mesh": ("critical", np.array(["spur", "spur", "bevel"])),
                        "critical_harmonic": ("critical", np.array([1, 2, 1])),
                        "critical_mode": ("critical", np.array([4, 4, 4])),
                        "critical_speed": ("critical", np.array([6000.0, 6040.0, 6010.0]))})
    assert speed_step(np.array([5900.0, 6000.0, 6050.0]), 1) == 100.0
    assert speed_step(np.array([5900.0]), 0) == 0.0
    assert critical_row(modes, "spur", 1, 4, 6050.0, 50.0) == 0
    assert critical_row(modes, "spur", 1, 4, 6050.1, 50.0) == -1
    assert critical_row(modes, "spur", 1, 3, 6000.0, 50.0) == -1
    assert critical_row(modes, "spur", 2, 4, 6000.0, 50.0) == 1
    assert critical_row(modes, "bevel", 1, 4, 6000.0, 5.0) == -1
