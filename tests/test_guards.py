"""Numerical guards (:mod:`pipeline.numerics`, docs/solvers.md §7): each one triggered on a
small two-gear study (a 30/30 spur pair, 500 N·m, one speed at 1,000 rpm, far below its mesh
mode) or on synthetic results, checking the log, the file attributes and, for the guards that
stop a stage, the error type and message."""

from __future__ import annotations

import copy
import logging
from types import SimpleNamespace

import numpy as np
import pytest
import scipy.sparse as sp

from pipeline import numerics
from pipeline.config.errors import ConfigError
from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.fem import assembly
from pipeline.fem.static import (
    SingularSupportError,
    bordered_matrix,
    rigid_modes,
    static_condition,
)
from pipeline.modal.analysis import modal_analysis
from pipeline.modal.campbell import campbell, speed_ratios
from pipeline.modal.eigen import ModalError, mean_modes
from pipeline.stages.basis import damped_drive_train
from pipeline.stages.model import compute_model
from pipeline.stages.modes import compute_modes, modes_guards
from pipeline.stages.report import diagnostics_section
from pipeline.stages.response import compute_response, response_guards
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import modes_slice, response_slice, ste_slice

from support import basis_of


def spur_pair_study() -> dict:
    """The default study cut to its spur pair: 30/30 teeth (centre distance 105 mm), the
    load inertia on the intermediate shaft, 500 N·m, one speed block of one speed at
    1,000 rpm (fe = 500 Hz, top line 3 kHz; the mesh mode lies near 4.4 kHz)."""
    cfg = load_yaml(DEFAULT_CONFIG_PATH)
    del cfg["shafts"]["output"]
    for name in ("bevel_pinion", "bevel_wheel"):
        del cfg["gears"][name]
    for name in ("spur_pinion", "spur_wheel"):
        cfg["gears"][name]["teeth"] = 30
    del cfg["meshes"]["bevel"]
    for name in ("B6", "B7", "B8"):
        del cfg["bearings"][name]
    cfg["bearings"]["B3"]["stiffness"]["axial"] = 1.0e8
    cfg["shafts"]["intermediate"]["origin"] = [0.03, 0.105, 0.0]
    cfg["inertias"]["load"] = {"shaft": "intermediate", "station": 0.3, "polar_inertia": 2.0}
    cfg["operating"]["output"] = {"shaft": "intermediate", "station": 0.3}
    cfg["operating"]["torques"] = [500.0]
    cfg["operating"]["speeds_rpm"] = [{"name": "low", "start": 1000.0, "stop": 1000.0,
                                       "num": 1}]
    cfg["meshes"]["spur"]["excitation"]["mean_stiffness"] = 3.2e8
    cfg["ste"]["points_per_period"] = 32
    cfg["cases"] = {"optimal": {"meshes": {"spur": {"excitation": {
        "harmonics": [{"order": 1, "amplitude": 0.1}]}}}}}
    cfg["export"] = {"speeds_rpm": [1000.0]}
    return cfg


def _case(cfg: dict):
    return prepare_study(copy.deepcopy(cfg), DEFAULT_CONFIG_PATH.parent).case("optimal")


def _model(case):
    stiffness = {m: compute_stiffness(compute_ste(ste_slice(case, m, "500")))
                 for m in case.meshes}
    return compute_model(case.config, stiffness, 500.0, case.name)


@pytest.fixture(scope="module")
def pair():
    """(case, model file, basis file) of :func:`spur_pair_study`."""
    case = _case(spur_pair_study())
    model = _model(case)
    return case, model, basis_of(case, "500", model)


def _tripped(ds) -> list[str]:
    return [n for n in ds.attrs["guards_tripped"].split(",") if n]


def test_guard_table_names_attributes_and_docs():
    """Invariant: one row per guard, unique names, an attribute for every non-error guard, a
    named exception for every error guard; docs/solvers.md §7 lists every guard."""
    names = [g.name for g in numerics.GUARDS]
    assert len(names) == len(set(names))
    for g in numerics.GUARDS:
        assert (g.attribute == "") == (g.action == "error") == bool(g.error)
    text = (DEFAULT_CONFIG_PATH.parents[1] / "docs" / "solvers.md").read_text(encoding="utf-8")
    assert all(f"| `{n}` |" in text for n in names)


def test_spur_pair_below_its_mesh_mode_runs_the_modes_stage(pair, caplog):
    """The bug of issue #15: the sweep lies far below the mesh mode; the modes stage tracks
    one mode with a note (attribute campbell_note, guard campbell_selection, a warning) and
    ends normally. Invariant checks: the note names the fall-back, the guard is the only
    one tripped, the other guards' measures are present."""
    case, model, basis = pair
    with caplog.at_level(logging.WARNING, logger="pipeline.stages.modes"):
        ds = compute_modes(modes_slice(case, "500"), model, basis)
    assert ds.sizes["track"] == 1
    assert "tracked the crossable mode of largest ρ" in ds.attrs["campbell_note"]
    assert _tripped(ds) == ["campbell_selection"]
    assert ds.attrs["guard_campbell_selection"] == 1.0
    assert ds.attrs["guard_campbell_tracking"] == 0.0
    assert 0 < ds.attrs["guard_static_condition"] < numerics.STATIC_CONDITION_LIMIT
    assert any("campbell_selection tripped" in r.getMessage() for r in caplog.records)


def test_no_mode_below_the_tracking_limit_tracks_up_to_the_mesh_mode(pair):
    """The untracked rule (every mode up to the limit) with a limit below the first mode
    raised ModalError("no oscillatory mode at the first speed") before; now it tracks the
    lowest modes up to the mode of largest ρ, with a note. Invariant: the tracks are the
    modes 0 … argmax ρ at the first speed (tracked_mean_mode), and their frequencies are
    finite; second path: campbell() itself returns zero tracks and a note."""
    case, model, basis_ds = pair
    built = damped_drive_train(model, basis_ds)
    matrices = assembly.assemble(built.model)
    result = modal_analysis(matrices, built.model, built.input_node, frequency_limit=6000.0,
                            speeds_rpm=[0.0, 600.0, 1200.0], campbell_limit=100.0)
    rho = result.indicators.mesh_ratio.max(axis=1)
    count = int(np.argmax(rho)) + 1
    diagram = result.campbell
    assert diagram.frequencies.shape == (3, count)
    assert sorted(diagram.mean_mode[0].tolist()) == list(range(count))
    assert np.all(np.isfinite(diagram.frequencies))
    assert "no mode at or below the Campbell limit 100 Hz" in diagram.note
    empty = campbell(matrices, built.model, result.basis, [0.0, 1200.0],
                     speed_ratios(built.model, result.basis, built.input_node),
                     frequency_limit=100.0)
    assert empty.frequencies.shape == (2, 0)
    assert "no oscillatory mode at or below 100 Hz" in empty.note


def test_campbell_tracking_guard_counts_lost_points(caplog):
    """Closed form on a synthetic diagram: 2 NaN points and 1 MAC below 0.5 of 6 → 3 lost;
    logged as a warning, attribute 3, tripped."""
    diagram = SimpleNamespace(frequencies=np.array([[100.0, 200.0], [101.0, np.nan],
                                                    [np.nan, 203.0]]),
                              mac=np.array([[1.0, 1.0], [0.99, np.nan], [np.nan, 0.3]]),
                              note="")
    with caplog.at_level(logging.WARNING, logger="pipeline.stages.modes"):
        attrs = modes_guards(diagram, {"guard_static_condition": 1e3, "guards_tripped": ""})
    assert attrs["guard_campbell_tracking"] == 3.0
    assert attrs["guards_tripped"] == "campbell_tracking"
    assert attrs["guard_static_condition"] == 1e3
    assert "campbell_tracking tripped" in caplog.text


def test_static_condition_closed_form_and_soft_bearing(pair, caplog):
    """Second method: κ₁ of a small bordered system equals numpy's exact 1-norm condition
    number (rtol 1e-12, n ≤ 4 is below the estimator's exact size). Trigger: the input
    shaft's bearings at 100 N/m radially (1e6 times softer) raise κ₁ (about 2e7 as given)
    past the limit: a warning and the model file's attribute."""
    k = sp.csr_matrix(np.array([[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]]))
    n = np.zeros((3, 0))
    assert static_condition(k, n) == pytest.approx(np.linalg.cond(k.toarray(), 1), rel=1e-12)
    free = sp.csr_matrix(np.array([[1.0, -1.0], [-1.0, 1.0]]))
    basis = np.array([[1.0], [1.0]]) / np.sqrt(2.0)
    a = bordered_matrix(free, basis).toarray()
    assert static_condition(free, basis) == pytest.approx(np.linalg.cond(a, 1), rel=1e-12)

    cfg = spur_pair_study()
    for bearing in ("B1", "B2"):  # input shaft held radially by the mesh alone
        # 100 N/m: the softest stiffness the plausibility ranges accept (study/plausibility.py)
        cfg["bearings"][bearing]["stiffness"].update(radial=100.0, tilt=1.0)
    with caplog.at_level(logging.WARNING, logger="pipeline.stages.model"):
        model = _model(_case(cfg))
    assert model.attrs["guard_static_condition"] > numerics.STATIC_CONDITION_LIMIT
    assert _tripped(model) == ["static_condition"]
    assert "static_condition tripped" in caplog.text


def test_free_mechanism_is_a_clear_error():
    """Error guard: the input shaft left axially free (B2's axial stiffness removed) stops
    the study at validation (ConfigError naming the zero-energy motion, from the same
    null-space check the model stage runs); on a bare matrix, a free spring pair where the
    supports allow no rigid mode is SingularSupportError."""
    cfg = spur_pair_study()
    del cfg["bearings"]["B2"]["stiffness"]["axial"]
    del cfg["bearings"]["B2"]["damping"]["axial"]
    with pytest.raises(ConfigError, match="zero-energy mode"):
        _case(cfg)
    free = sp.csr_matrix(np.array([[1.0, -1.0], [-1.0, 1.0]]))
    with pytest.raises(SingularSupportError, match="under-constrained"):
        rigid_modes(free, expected=0)


def test_eigen_residual_is_a_clear_error(pair):
    """Error guard: an eigenpair residual above max_residual stops the modal solve with
    ModalError and the measured residual (1e-30 is below any round-off)."""
    _, model, basis_ds = pair
    built = damped_drive_train(model, basis_ds)
    matrices = assembly.assemble(built.model)
    with pytest.raises(ModalError, match="residual"):
        mean_modes(matrices, count=4, model=built.model, max_residual=1e-30)


def test_harmonic_truncation_and_modal_residual_trip_on_the_stage(pair, caplog):
    """Trigger on the response stage: one harmonic per mesh (the fundamental is the outer
    shell: share 1) and the modes up to 600 Hz only (the first mode left out at 702 Hz
    against the 500 Hz line: (500/702)² ≈ 0.5 of that line); both guards warn and are
    flagged."""
    case, model, basis = pair
    piece = response_slice(case, "500", "low")
    piece["solver"] = dict(piece["solver"], harmonics=1)
    piece["modal"] = dict(piece["modal"], max_frequency=600.0)
    with caplog.at_level(logging.WARNING, logger="pipeline.stages.response"):
        ds = compute_response(piece, model, basis)
    assert ds.attrs["guard_harmonic_truncation"] == pytest.approx(1.0)
    assert ds.attrs["guard_modal_residual"] > numerics.MODAL_RESIDUAL_TOL
    assert set(_tripped(ds)) == {"harmonic_truncation", "modal_residual"}
    assert "harmonic_truncation tripped" in caplog.text
    assert "modal_residual tripped" in caplog.text


def test_response_guards_clear_on_the_spur_pair(pair):
    """Invariant: the study's own settings (6 harmonics, the band rule) trip no response
    guard; the modal residual measure stays below (1/2)² (the 2× rule of docs/solvers.md
    §3, at most 1/4 of the top line's share)."""
    case, model, basis = pair
    ds = compute_response(response_slice(case, "500", "low"), model, basis)
    assert ds.attrs["guards_tripped"] == ""
    assert ds.attrs["guard_harmonic_truncation"] < numerics.HARMONIC_SHARE_TOL
    assert 0 < ds.attrs["guard_modal_residual"] <= 0.25


def test_response_guards_on_synthetic_results(caplog):
    """Trigger on synthetic results: one unstable speed, one speed whose stability margin
    missed its step-error tolerance, a Newmark speed not periodic (change 0.2 > 0.05) and
    two contact-loss points; each logged and flagged with its count or measure."""
    n_speed, n_line = 3, 2
    resp = SimpleNamespace(
        stable=np.array([True, False, True]),
        diagnostics={"stability_unconverged": 1, "period_change": np.array([1e-4, 0.2, 1e-3])},
        stability_reason=("", "time integration not periodic: …", ""),
        mesh_force=np.ones((n_speed, 1, n_line), complex), line_members=(),
        mesh_orders=np.zeros((n_line, 1)), harmonics=1,
        frequencies=np.ones((n_speed, n_line)), outputs={})
    contact = SimpleNamespace(loss=np.array([[True], [True], [True]]))
    options = SimpleNamespace(method="newmark", reduction="direct")
    with caplog.at_level(logging.WARNING, logger="pipeline.stages.response"):
        attrs = response_guards(resp, contact, options, None, None, "b")
    assert attrs["guard_unstable_speeds"] == 1.0
    assert attrs["guard_stability_margin_error"] == 1.0
    assert attrs["guard_newmark_transient"] == pytest.approx(0.2)
    assert attrs["guard_contact_loss"] == 2.0
    assert attrs["guards_tripped"].split(",") == ["unstable_speeds", "stability_margin_error",
                                                  "newmark_transient", "contact_loss"]
    for name in ("unstable_speeds", "stability_margin_error", "newmark_transient",
                 "contact_loss"):
        assert f"{name} tripped" in caplog.text


def test_top_harmonic_share_closed_form():
    """Closed form: lines at orders 0, 1, 2, 3 with |F| = 5, 4, 2, 0.4, N = 3 → 0.4/4 = 0.1;
    a line where an order-1 point coincides with an order-3 point is not on the shell."""
    force = np.array([[[5.0, 4.0, 2.0, 0.4]]], complex)
    members = tuple(np.array([[k]]) for k in range(4))
    freq = np.array([[0.0, 1.0, 2.0, 3.0]])
    assert numerics.top_harmonic_share(force, members, 1, 3, freq) == pytest.approx(0.1)
    shared = members[:3] + (np.array([[3], [1]]),)
    assert numerics.top_harmonic_share(force, shared, 1, 3, freq) == 0.0


def test_modal_residual_share_closed_form():
    """Closed form: lines 100 Hz (|X| 1) and 400 Hz (|X| 0.5), f_cut 800 Hz →
    max(1/64, 0.25 · 0.5) = 0.125; the 0 Hz line and f_cut = inf count for nothing."""
    freq = np.array([[0.0, 100.0, 400.0]])
    loads = np.array([[[9.0, 1.0, 0.5]]])
    assert numerics.modal_residual_share(freq, loads, 800.0) == pytest.approx(0.125)
    assert numerics.modal_residual_share(freq, loads, np.inf) == 0.0


def test_report_lists_tripped_guards_or_one_clear_line(tmp_path):
    """The report's Numerical diagnostics section: one row per tripped guard from the modes
    and response files' attributes, the Campbell note; "All guards clear." otherwise."""
    import xarray as xr

    from pipeline.paths import PATTERNS

    case = {"name": "c", "torques": ["500"],
            "config": {"operating": {"speeds_rpm": [{"name": "low"}]}}}
    modes = tmp_path / PATTERNS["modes"].format(case="c", torque="500")
    response = tmp_path / PATTERNS["response"].format(case="c", torque="500", block="low")
    for path in (modes, response):
        path.parent.mkdir(parents=True, exist_ok=True)
    xr.Dataset(attrs={"guards_tripped": "", "campbell_note": ""}).to_netcdf(modes)
    xr.Dataset(attrs={"guards_tripped": "", "guard_contact_loss": 0.0}).to_netcdf(response)
    clear = diagnostics_section([case], tmp_path)
    assert "All guards clear." in clear and "<table>" not in clear
    xr.Dataset(attrs={"guards_tripped": "campbell_selection", "guard_campbell_selection": 1.0,
                      "campbell_note": "tracked the mode of largest ρ"}).to_netcdf(modes)
    xr.Dataset(attrs={"guards_tripped": "contact_loss", "guard_contact_loss": 2.0}
               ).to_netcdf(response)
    page = diagnostics_section([case], tmp_path)
    assert "All guards clear." not in page
    assert page.count("<tr>") == 3  # header + two guards
    assert "<td class=\"l\">contact_loss</td>" in page and "tracked the mode of largest ρ" in page
