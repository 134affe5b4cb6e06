"""The response stage on the default study: quasi-static limit and the paper's section 5
claim (the 1·fe2 line of bearing B5 doubles from case optimal to case realistic)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.stages.model import compute_model
from pipeline.stages.response import compute_response
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import modes_slice, response_slice, ste_slice

from support import basis_of


@pytest.fixture(scope="module")
def study():
    return prepare_study(load_yaml(DEFAULT_CONFIG_PATH),
                             DEFAULT_CONFIG_PATH.parent)


def _model(case, label):
    stiffness = {m: compute_stiffness(compute_ste(ste_slice(case, m, label)))
                 for m in case.meshes}
    return stiffness, compute_model(case.config, stiffness, case.torque(label), case.name)


def _response(case, label, speeds, model):
    piece = response_slice(case, label, case.speed_blocks[0].name)
    piece["block"] = {"name": "test", "values": list(speeds)}
    return compute_response(piece, model, basis_of(case, label, model))


def _line(ds, orders, shaft_orders=None):
    """Index of the line with the given (p, q) mesh orders and shaft orders (default 0)."""
    so = ds["shaft_order"].values
    want = np.zeros(so.shape[1]) if shaft_orders is None else shaft_orders
    hits = np.flatnonzero(np.all(np.isclose(ds["mesh_order"].values, orders), axis=1)
                          & np.all(np.isclose(so, want), axis=1))
    assert hits.size == 1, (orders, shaft_orders)
    return int(hits[0])


def test_quasi_static_limit(study):
    """Invariant (docs/equations.md §2): as speed → 0, D q reproduces the loaded STE lines of the
    stiffness stage and the 0 Hz bearing loads the model stage's static loads (1e-6)."""
    case = study.case("designed")
    stiffness, model = _model(case, "955")
    ds = _response(case, "955", [0.05], model)
    for m, mesh in enumerate(ds["mesh"].values):
        ste = stiffness[str(mesh)]["ste_harmonic"]
        for n in range(0, 4):
            orders = [n, 0] if m == 0 else [0, n]
            got = complex(ds["dynamic_transmission_error"].values[0, m, _line(ds, orders)])
            want = complex(ste.sel(order=float(n)))
            assert abs(got - want) <= 1e-6 * abs(complex(ste.sel(order=0.0))), (mesh, n)
    mean = ds["bearing_load"].values[0, :, :, _line(ds, [0, 0])].real
    static = model["mean_bearing_load"].values
    np.testing.assert_allclose(mean, static, atol=1e-6 * np.abs(static).max())
    # the spur pinion's runout: the once-per-revolution STE line (mesh order 1/31) and the
    # sidebands of the mesh lines (orders n ± 1/31) are reproduced at their shaft orders
    ste = stiffness["spur"]["ste_harmonic"]
    shafts = ds["shaft"].values.tolist()
    for n, j in ((0, 1), (1, 1), (1, -1), (2, 1)):
        j_s = np.zeros(len(shafts))
        j_s[shafts.index("input")] = j
        got = complex(ds["dynamic_transmission_error"].values[0, 0, _line(ds, [n, 0], j_s)])
        want = complex(ste.values[np.argmin(np.abs(ste["order"].values - (n + j / 31)))])
        assert abs(got - want) <= 1e-6 * abs(complex(ste.sel(order=0.0))), (n, j)
    assert abs(complex(ste.sel(order=1 / 31, method="nearest"))) > 4e-6    # 5 µm runout


def test_designed_case_shows_sidebands_in_the_spectra(study):
    """Reference: modulation kinematics (the stiffness line at fe1 times the runout line at
    f_input). The default case `designed` (5 µm spur-pinion runout) has lines at
    fe1 ± k·f_input with their mesh and shaft orders; the spectra (the report's and the
    exports' labels) name them fe1+f_input, fe1−f_input, ASCII fe1-f_input; their
    frequencies are fe1 ± fe1/31; at B1 the first sidebands are within 20 dB of fe1."""
    from pipeline.signal.line_spectra import compute_spectra
    from pipeline.signal.lines import ascii_label

    case = study.case("designed")
    _, model = _model(case, "955")
    ds = _response(case, "955", [6000.0], model)
    assert ds.attrs["shaft_harmonics"] == 3
    assert ds["shaft_order"].attrs["units"] == "1" and "long_name" in ds["shaft_order"].attrs
    sp = compute_spectra(ds)
    labels = [str(v) for v in sp["order_label"].values]
    fe1 = float(ds["mesh_frequency"].values[0, 0])
    mag = sp["bearing_load_magnitude"].sel(bearing="B1").isel(speed=0).max("component").values
    for label, f in (("fe1+f_input", fe1 * 32 / 31), ("fe1\u2212f_input", fe1 * 30 / 31),
                     ("f_input", fe1 / 31), ("2\u00b7fe1+f_input", fe1 * 63 / 31)):
        i = labels.index(label)
        np.testing.assert_allclose(float(sp["frequency"].values[0, i]), f, rtol=1e-12)
    i1, i_plus = labels.index("fe1"), labels.index("fe1+f_input")
    assert mag[i_plus] > 0.1 * mag[i1]
    assert ascii_label("fe1\u2212f_input") == "fe1-f_input"
    assert "f_input = speed of shaft input" in sp.attrs["order_label_meshes"]
    # stable, with a decaying free vibration (quasi-static: no mode in the monodromy band)
    assert ds["stable"].values.all() and ds["stability_margin"].attrs["units"] == "1"
    assert np.all(ds["stability_margin"].values < 0)


@pytest.fixture(scope="module")
def nominal(study):
    """B5 line 1·fe2 at 6000 rpm, every torque: optimal, realistic, and realistic with the
    first harmonics only (a1 = 0.1 spur, 0.2 bevel)."""
    out = {}
    first_only = copy.deepcopy(study.case("realistic"))
    for mesh in ("spur", "bevel"):
        harmonics = first_only.config["meshes"][mesh]["excitation"]["harmonics"]
        del harmonics[1:]
    for name, case in (("optimal", study.case("optimal")),
                       ("realistic", study.case("realistic")), ("first_only", first_only)):
        for label in case.torque_labels:
            _, model = _model(case, label)
            ds = _response(case, label, [6000.0], model)
            b5 = ds["bearing_load"].sel(bearing="B5").values[0]
            out[name, label] = (ds, b5)
    return out


def test_b5_line_fe2_doubles_when_the_bevel_fluctuation_doubles(nominal, study):
    """The paper (section 5): 1·fe2 on B5 in case 2 is twice case 1, because the bevel
    stiffness fluctuation is doubled. Where the response is linear in the fluctuation (first
    harmonics only), the ratio is within 10 % of 2 for Fx, Fy, Fz at every torque."""
    for label in study.case("optimal").torque_labels:
        ds, optimal = nominal["optimal", label]
        _, doubled = nominal["first_only", label]
        line = _line(ds, [0, 1])
        ratio = np.abs(doubled[:3, line]) / np.abs(optimal[:3, line])
        assert np.all(np.abs(ratio - 2.0) < 0.2), (label, ratio)


def test_realistic_case_shows_more_lines(nominal, study):
    """The paper: the spectra of case 2 are richer than those of case 1 (lines above 1e-3 of
    the largest dynamic line of B5, all components)."""
    for label in study.case("optimal").torque_labels:
        counts = []
        for name in ("optimal", "realistic"):
            ds, b5 = nominal[name, label]
            dynamic = np.abs(np.delete(b5, _line(ds, [0, 0]), axis=1))
            counts.append(int(np.count_nonzero(dynamic > 1e-3 * dynamic.max())))
        assert counts[1] > counts[0], counts


def test_speed_chunks_give_the_same_response(study, monkeypatch):
    """Second computation: solving a block in chunks of one speed (progress logging) gives
    the same lines as one solve of the whole block (1e-12)."""
    from pipeline.stages import response

    case = study.case("optimal")
    _, model = _model(case, "500")
    whole = _response(case, "500", [5000.0, 5500.0, 6000.0], model)
    monkeypatch.setattr(response, "SPEEDS_PER_CHUNK", 1)
    chunked = _response(case, "500", [5000.0, 5500.0, 6000.0], model)
    for name in ("bearing_load", "dynamic_transmission_error", "frequency"):
        np.testing.assert_allclose(chunked[name].values, whole[name].values, rtol=1e-12,
                                   atol=1e-12 * np.abs(whole[name].values).max())


def test_harmonic_balance_agrees_with_newmark_on_the_default_study(study):
    """Second solver: the default solver (reduced harmonic balance, modal with residual) and
    the Newmark reference (average acceleration, Richardson-extrapolated) agree within 1 % on
    the DTE and B5 load lines of the first three harmonics of both meshes, at two speeds: on
    the resonance 2·fe1 = 4.78 kHz named in the critical-speed table (4627 rpm, torsional mode
    of the input shaft, ρ = 0.70) and at the nominal 6000 rpm (two speeds only: with the
    physical damping Newmark's transients are longer and this test dominated the suite).
    Errors are relative to the largest of these
    lines of the same output; gyroscopic terms off in both (Newmark does not model them); the
    balance keeps its default 6 harmonics per mesh. Newmark runs on every mode (it has no
    residual correction, and the bearing loads need the quasi-static part of the high modes)."""
    case = study.case("realistic")
    _, model = _model(case, "955")
    speeds = [4627.0, 6000.0]
    results = {}
    for method in ("harmonic_balance", "newmark"):
        piece = response_slice(case, "955", "nominal")
        piece["block"] = {"name": "test", "values": speeds}
        piece["solver"].update(method=method, gyroscopic=False, richardson=True)
        # the balance: modes to 25 kHz and the static residual correction; Newmark: every mode
        piece["modal"]["max_frequency"] = 25000.0 if method == "harmonic_balance" else 1e9
        results[method] = compute_response(
            piece, model, basis_of(case, "955", model, piece["modal"]["max_frequency"]))
    hb, nm = results["harmonic_balance"], results["newmark"]
    # both periodic and stable; the same stability check (margin per speed) for both solvers
    assert hb["stable"].values.all() and nm["stable"].values.all()
    np.testing.assert_allclose(nm["stability_margin"].values, hb["stability_margin"].values,
                               rtol=1e-6)
    orders = [[n, 0] for n in (1, 2, 3)] + [[0, n] for n in (1, 2, 3)]
    for name, pick in (("dynamic_transmission_error", lambda ds: ds.values),
                       ("bearing_load", lambda ds: ds.sel(bearing="B5").values[:, :3])):
        a = np.stack([pick(hb[name])[..., _line(hb, o)] for o in orders], axis=-1)
        b = np.stack([pick(nm[name])[..., _line(nm, o)] for o in orders], axis=-1)
        scale = np.abs(a).max(axis=-1, keepdims=True)
        assert np.all(np.abs(a - b) <= 0.01 * scale), (name, (np.abs(a - b) / scale).max())


def test_resonance_peak_sits_at_the_top_critical_speed(study):
    """The modes stage's top critical crossing (largest ρ within the sweep) is where the
    response stage shows the resonance peak of that order's DTE line and of its largest
    bearing load (within 1.5 %: the
    Campbell crossing is that of the mean system, and the stiffness fluctuation and damping
    shift the forced peak slightly; measured 0.9 % below), and the peak DTE/STE is of the order
    of ρ/(2ζ) (docs/modes.md §2; factor 2)."""
    from pipeline.stages.modes import compute_modes

    case = study.case("optimal")
    stiffness, model = _model(case, "955")
    piece = modes_slice(case, "955")
    piece["modal"]["campbell_speeds_rpm"] = list(np.linspace(3500.0, 6500.0, 31))
    modes = compute_modes(piece, model, basis_of(case, "955", model))
    top = 0
    mesh = str(modes["critical_mesh"].values[top])
    h = int(modes["critical_harmonic"][top])
    n_crit = float(modes["critical_speed"][top])
    rho = float(modes["critical_mesh_energy_ratio"][top])
    zeta = float(modes["critical_damping_ratio"][top])
    speeds = np.arange(round(n_crit) - 150.0, round(n_crit) + 151.0, 10.0)
    ds = _response(case, "955", speeds, model)
    m = list(ds["mesh"].values).index(mesh)
    orders = [h, 0] if m == 0 else [0, h]
    dte = np.abs(ds["dynamic_transmission_error"].values[:, m, _line(ds, orders)])
    peak = speeds[int(np.argmax(dte))]
    assert abs(peak - n_crit) <= 0.015 * n_crit, (peak, n_crit)
    # the largest bearing load of that line (over every bearing and component) peaks there
    loads = np.abs(ds["bearing_load"].values[..., _line(ds, orders)])  # speed, bearing, comp
    at = speeds[int(np.argmax(loads.reshape(speeds.size, -1).max(axis=1)))]
    assert abs(at - n_crit) <= 0.015 * n_crit, (at, n_crit)
    ste = abs(complex(stiffness[mesh]["ste_harmonic"].sel(order=float(h))))
    amplification = dte.max() / ste
    assert 0.5 * rho / (2 * zeta) < amplification < 2.0 * rho / (2 * zeta), (
        amplification, rho / (2 * zeta))
