"""Dynamic equilibrium of the bearing loads on the default study (issue #11, item 3).

Mesh, shaft and gear-body forces are internal, so at every line of the response the loads of
the bearings to ground balance the inertia of the whole train (pipeline.fem.damping, eq. 1):

    Σ_b F_b = Eᵀ_F F + ω² Eᵀ_F M X,
    Σ_b (p_b × F_b + M_b) = Eᵀ_M F + ω² Eᵀ_M M X − iω Σ_s Ω_s Eᵀ_M G_s X,

F the static torque load (0 Hz line only), E the rigid motions of the train. Reference kind:
this balance is Newton's second law for the whole train, evaluated from the displacement lines
X of the same solve (all DoFs as an extra output), independent of how the bearing loads are
formed. Tolerance 1e-6 of the line's largest bearing force (forces) and of the largest moment
about the origin (moments) for the lines above 1e-7 of the speed's largest force, and 1e-12
of that largest for the weaker lines (measured ≤ 1.3e-13), with the default damping (modal
ratio 0.02, mesh ratio 0.05, bearing damping), for the direct reduction and for the modal one
on every mode (the modal truncation error is not a damping leak). Measured: direct ≤ 4e-9
(forces and moments), modal on every mode ≤ 4e-9 (forces), 3e-7 (moments).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp

from pipeline.config.errors import ConfigError
from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.dynamics.harmonic_balance import solve_harmonic_balance
from pipeline.dynamics.model import OutputOperator, displacement_output, modal_reduction
from pipeline.fem import assembly, static
from pipeline.fem.damping import rigid_motions
from pipeline.stages.basis import damped_drive_train
from pipeline.stages.model import compute_model, stored_drive_train
from pipeline.stages.response import compute_response, elastic_bearing_load, mesh_lines
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import response_slice, ste_slice
from pipeline.study.solver import solver_options

from support import basis_of

SPEEDS = (4400.0, 6000.0)
#: lines below this share of the speed's largest bearing force (−140 dB; far lattice corners
#: such as 6·fe1 + 6·fe2 are ~1e-22 of the largest, products of twelve fluctuation terms) are
#: held to 1e-12 of that largest force instead of their own: the modal path's complex modes
#: are accurate to ~1e-8 of the largest receptance only
FLOOR = 1e-7
TORQUE = "955"


@pytest.fixture(scope="module")
def study():
    study = prepare_study(load_yaml(DEFAULT_CONFIG_PATH),
                              DEFAULT_CONFIG_PATH.parent)
    case = study.case("optimal")
    stiffness = {m: compute_stiffness(compute_ste(ste_slice(case, m, TORQUE)))
                 for m in case.meshes}
    model_ds = compute_model(case.config, stiffness, case.torque(TORQUE), case.name)
    return case, stiffness, model_ds, basis_of(case, TORQUE, model_ds)


def _piece(case, reduction, max_frequency=None):
    piece = response_slice(case, TORQUE, case.speed_blocks[0].name)
    piece["block"] = {"name": "test", "values": list(SPEEDS)}
    piece["solver"] = {**piece["solver"], "reduction": reduction}
    if max_frequency is not None:
        piece["modal"] = {"max_frequency": max_frequency}
    return piece


def _solve(piece, model_ds, basis_ds, basis_hook=None):
    """The response stage's system (pipeline.stages.response.compute_response) solved with every DoF
    as an extra output, with its own modes of the same matrices; ``basis_ds`` None: the model
    file's train without group damping (bearings and meshes only). Returns (response, drive
    train, matrices, shaft speeds, static load)."""
    built = (stored_drive_train(model_ds) if basis_ds is None
             else damped_drive_train(model_ds, basis_ds))
    model = built.model
    matrices = assembly.assemble(model)
    meshes = mesh_lines(model_ds, model, matrices, piece["clocking_deg"])
    speeds = np.asarray(SPEEDS)
    ratio = dict(zip(model_ds["shaft"].values.tolist(),
                     model_ds["shaft_speed_ratio"].values.tolist(), strict=True))
    teeth = model_ds["pinion_teeth"].values
    fe = np.stack([teeth[i] * abs(ratio[model.nodes[m.nodes[0]].shaft]) * speeds / 60.0
                   for i, m in enumerate(model.meshes)], axis=1)
    shaft_speeds = {s: ratio[s] * 2.0 * np.pi * speeds / 60.0 for s in ratio}
    bk, bc = static.bearing_load_operators(model)
    outputs = [OutputOperator("bearings", bk, bc),
               displacement_output("q", np.arange(model.n_dof), model.n_dof)]
    rigid = static.rigid_modes(matrices.stiffness, expected=None, model=model)
    load, _ = static.balanced_torque_load(model, rigid, built.input_node,
                                          built.input_torque(float(model_ds["input_torque"])),
                                          built.output_node)
    harmonics = piece["solver"]["harmonics"]
    top = piece["modal"].get("max_frequency") or 2.0 * harmonics * fe.max()
    basis = modal_reduction(matrices, max_frequency=top, damping_ratio=None)
    if basis_hook is not None:
        basis = basis_hook(basis)
    resp = solve_harmonic_balance(matrices, meshes, fe, outputs, solver_options(piece["solver"]),
                                  basis, shaft_speeds=shaft_speeds, static_load=load,
                                  stability="none")
    return resp, model, matrices, shaft_speeds, load


def _imbalance(resp, model, matrices, shaft_speeds, load) -> tuple[np.ndarray, np.ndarray]:
    """Residual of eq. (1) of the module docstring, forces then moments about the origin:
    (relative to the line's largest bearing force, resp. moment, (n_speed, n_line, 2); the
    share of the line's largest force in the speed's largest, (n_speed, n_line))."""
    nb = len(model.bearings)
    ns, _, nl = resp.outputs["bearings"].shape
    loads = resp.outputs["bearings"].reshape(ns, nb, 6, nl)
    x = resp.outputs["q"]
    e = rigid_motions(model)
    ground = [i for i, b in enumerate(model.bearings) if b.other is None]
    p = np.array([model.nodes[model.bearings[i].node].position for i in ground])
    out = np.zeros((ns, nl, 2))
    share = np.zeros((ns, nl))
    for s in range(ns):
        for line in range(nl):
            w = 2.0 * np.pi * resp.frequencies[s, line]
            q = x[s, :, line]
            gyro = sum(shaft_speeds[k][s] * (matrices.gyroscopic[k] @ q) for k in shaft_speeds)
            inertia = e.T @ (w**2 * (matrices.mass @ q) - 1j * w * gyro)
            if abs(w) == 0.0:
                inertia = inertia + e.T @ load
            f = loads[s, ground, :3, line]
            moment = np.cross(p, f) + loads[s, ground, 3:, line]
            out[s, line, 0] = np.abs(f.sum(axis=0) - inertia[:3]).max() / np.abs(f).max()
            out[s, line, 1] = (np.abs(moment.sum(axis=0) - inertia[3:]).max()
                               / np.abs(moment).max())
            share[s, line] = np.abs(f).max()
        share[s] /= share[s].max()
    return out, share


def _check_balance(resp, tol: float = 1e-6) -> None:
    """Every line above FLOOR of the speed's largest to ``tol`` of its own largest load, the
    weaker lines to 1e-12 of the speed's largest (round-off)."""
    rel, share = _imbalance(*resp)
    strong = share >= FLOOR
    assert rel[strong].max() < tol, rel[strong].max(axis=0)
    weak = (rel * share[..., None])[~strong]
    assert weak.size == 0 or weak.max() < 1e-12, weak.max()


@pytest.fixture(scope="module")
def solved(study):
    case, _, model_ds, basis_ds = study
    return {name: _solve(_piece(case, reduction, top), model_ds, basis_ds)
            for name, reduction, top in (("direct", "direct", None), ("modal", "modal", None),
                                         ("modal_all", "modal", 1e9))}


@pytest.mark.parametrize("name", ["direct", "modal_all"])
def test_bearing_loads_balance_the_inertia_of_the_train(solved, name):
    """Eq. (1), every line and speed, default damping, 1e-6 (see the module docstring)."""
    _check_balance(solved[name])


def test_reductions_agree(solved):
    """Both reductions solve the same damped system: modal on every mode equals direct to 1e-9
    of the largest bearing load of the speed; with the default truncation (2 × the top line,
    static residual correction) to 1e-3 (measured 5e-5)."""
    direct = solved["direct"][0].outputs["bearings"]
    scale = np.abs(direct).max(axis=(1, 2))[:, None, None]
    for name, tol in (("modal_all", 1e-9), ("modal", 1e-3)):
        gap = np.abs(solved[name][0].outputs["bearings"] - direct) / scale
        assert gap.max() < tol, (name, gap.max())


def test_modal_damping_on_the_supported_modes_breaks_the_balance(study):
    """Negative control: the former damping (modal ratio 0.02 as diag(2ζω) on the modes of the
    supported train, i.e. M Φ diag(2ζω) Φᵀ M) on the model without the fitted group damping
    leaves the bearing loads off eq. (1) by more than 1 % at some line."""
    case, _, undamped, _ = study   # the model file's train: bearing and mesh damping only

    def old(basis):
        return dataclasses.replace(basis, damping_matrix=basis.damping_matrix
                                   + np.diag(2.0 * 0.02 * basis.omega))

    piece = _piece(case, "modal", 1e9)
    rel, share = _imbalance(*_solve(piece, undamped, None, basis_hook=old))
    assert rel[share >= FLOOR][:, 0].max() > 1e-2
    # without it, the same model balances (the control is about the damping only)
    piece["solver"] = {**piece["solver"], "reduction": "direct"}
    _check_balance(_solve(piece, undamped, None))


@pytest.mark.parametrize("reduction", ["direct", "modal"])
def test_the_stage_writes_both_bearing_load_forms_of_this_system(study, solved, reduction):
    """The response stage solves this very system (1e-9) and gives both forms of
    docs/equations.md §6: bearing_load = K_B X + iω C_B X as written and bearing_load_elastic =
    K_B X derived from it (elastic_bearing_load; second method: independently from X, 1e-9 of
    the largest line); the file holds no second copy."""
    case, _, model_ds, basis_ds = study
    ds = compute_response(_piece(case, reduction), model_ds, basis_ds)
    assert "bearing_load_elastic" not in ds
    derived = elastic_bearing_load(ds)
    resp, model, *_ = solved[reduction]
    nb = len(model.bearings)
    ns, _, nl = resp.outputs["bearings"].shape
    want = resp.outputs["bearings"].reshape(ns, nb, 6, nl)
    got = ds["bearing_load"].values
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * np.abs(want).max())
    bk, bc = static.bearing_load_operators(model)
    x = resp.outputs["q"]
    elastic = np.einsum("rn,snl->srl", bk.toarray(), x).reshape(ns, nb, 6, nl)
    np.testing.assert_allclose(derived.values, elastic, rtol=0,
                               atol=1e-9 * np.abs(elastic).max())
    velocity = (1j * 2.0 * np.pi * resp.frequencies[:, None, :]
                * np.einsum("rn,snl->srl", bc.toarray(), x)).reshape(ns, nb, 6, nl)
    np.testing.assert_allclose(got - derived.values, velocity, rtol=0,
                               atol=1e-9 * np.abs(want).max())
    assert derived.attrs["units"] == "N or N*m"
    assert np.abs(velocity).max() > 1e-3 * np.abs(want).max()  # the forms do differ


def test_basis_file_carries_the_fitted_group_damping(study):
    """The basis file (not the model file, so that a damping edit reruns no model stage):
    β_g, α_s ≥ 0 per group, the fit's ratios and spread, no ground leak; its damping matrix
    is that of its stored damped train (pipeline.stages.basis.damped_drive_train checks it and
    refuses a file whose matrix was altered)."""
    case, _, model_ds, basis_ds = study
    assert model_ds.attrs.get("damping_fit_target") is None   # the fit is the basis stage's
    model_ds = basis_ds
    assert model_ds.attrs["damping_ground_leak"] < 1e-12
    assert model_ds.attrs["damping_fit_target"] == 0.02
    ratios = model_ds["damping_fit_ratio"].values
    assert ratios.size > 10 and np.all(ratios > 0)
    assert model_ds.attrs["damping_fit_spread_min"] == pytest.approx(ratios.min() / 0.02 - 1)
    assert np.all(model_ds["damping_stiffness_coefficient"].values >= 0)
    kinds = model_ds["damping_group_kind"].values
    assert np.all(model_ds["damping_mass_coefficient"].values[kinds != "shaft"] == 0)
    broken = model_ds.copy()
    broken["damping_value"] = broken["damping_value"] * 1.001
    with pytest.raises(RuntimeError, match="damping matrix.*rerun the basis stage"):
        damped_drive_train(study[2], broken)
    assert sp.issparse(assembly.assemble(damped_drive_train(study[2], basis_ds).model).damping)
    altered = study[2].copy()
    altered["stiffness_value"] = altered["stiffness_value"] * 1.001
    with pytest.raises(RuntimeError, match="model file's stiffness matrix.*rerun the model"):
        stored_drive_train(altered)
    with pytest.raises(RuntimeError, match="model file's stiffness matrix.*rerun the basis"):
        damped_drive_train(altered, basis_ds)


def test_rayleigh_mass_is_refused(study):
    """damping.rayleigh_mass > 0 acts on the inertial ground: a ConfigError naming the key."""
    case, _, _, _ = study
    raw = load_yaml(DEFAULT_CONFIG_PATH)
    raw["damping"]["rayleigh_mass"] = 5.0
    with pytest.raises(ConfigError, match="damping.rayleigh_mass.*inertial ground"):
        prepare_study(raw, DEFAULT_CONFIG_PATH.parent)
