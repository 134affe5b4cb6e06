"""Model and response stages with meshes distributed over the face width
(``meshes.<name>.slices``, ``meshes.<name>.misalignment``) on the default study."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from pipeline.config.errors import ConfigError
from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.stages.model import compute_model
from pipeline.stages.response import compute_response
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import modes_slice, response_slice, ste_slice

from support import basis_of


def _case(slices, misalignment=None):
    raw = copy.deepcopy(load_yaml(DEFAULT_CONFIG_PATH))
    for name in ("spur", "bevel"):
        raw["meshes"][name]["slices"] = slices
    if misalignment is not None:  # synthetic excitation: the case realistic only
        raw["cases"]["realistic"]["meshes"]["spur"]["misalignment"] = misalignment
    return prepare_study(raw, DEFAULT_CONFIG_PATH.parent).case("realistic")


def _model(case, label="955"):
    stiffness = {m: compute_stiffness(compute_ste(ste_slice(case, m, label)))
                 for m in case.meshes}
    return stiffness, compute_model(case.config, stiffness, case.torque(label), case.name)


def _response(case, speeds, model, label="955"):
    piece = response_slice(case, label, case.speed_blocks[0].name)
    piece["block"] = {"name": "test", "values": list(speeds)}
    return compute_response(piece, model, basis_of(case, label, model))


@pytest.fixture(scope="module")
def runs():
    out = {}
    for key, (slices, fma) in {"point": (1, None), "sliced": (5, None),
                               "misaligned": (5, 20e-6)}.items():
        case = _case(slices, fma)
        stiffness, model = _model(case)
        out[key] = (case, stiffness, model)
    return out


def test_model_file_rows_loads_and_centroid(runs):
    """Kind: equilibrium and closed form. With 5 slices on both meshes the slice loads carry
    the driver torque of the point element, Σ W_s r_s = T (1e-9; spur: Σ W_s = T/r_b1);
    without misalignment the centroid of the spur mesh (moved by shaft bending only) stays
    inside the middle third of the face (a linear load distribution fully in contact), with
    f_ma = 20 µm it moves towards the closer end by about k̄ f_ma b/(12 F) (the uniform
    foundation on rigid supports; the shafts' compliance lets the tilt relieve part of it:
    between 10 % and 100 % of it); no spur slice opens. The bevel pinion's shaft bending
    opens a bevel slice (toe or heel): it is counted in ``mesh_open_slices`` and logged."""
    _, _, point = runs["point"]
    for key in ("sliced", "misaligned"):
        _, _, ds = runs[key]
        assert ds.sizes["mesh_row"] == 10
        rows = ds["mean_mesh_row_load"].values
        owner = ds["mesh_row_mesh"].values
        config = runs[key][0].config
        for m, name in enumerate(("spur", "bevel")):
            shaft = config["gears"][config["meshes"][name]["driver"]]["shaft"]
            axis = np.asarray(config["shafts"][shaft]["axis"], float)
            axis /= np.linalg.norm(axis)
            lever = ds["mesh_row_vector"].values[owner == m, 3:6] @ axis
            torque = point["mean_mesh_force"].values[m] * (
                point["mesh_vector"].values[m, 3:6] @ axis)
            # the driver torque is carried by the slices (levers ∝ cone distance for bevels)
            assert rows[owner == m] @ lever == pytest.approx(torque, rel=1e-9)
        assert rows[owner == 0].sum() == pytest.approx(float(point["mean_mesh_force"][0]),
                                                       rel=1e-9)
        np.testing.assert_allclose(ds["mean_mesh_force"].values,
                                   [rows[owner == m].sum() for m in range(2)], rtol=1e-12)
        assert int(ds["mesh_open_slices"][0]) == 0
        assert int(ds["mesh_open_slices"][1]) == int(np.count_nonzero(rows[owner == 1] < 0))
    b = 0.04
    e_aligned = float(runs["sliced"][2]["mesh_load_centroid"][0])
    assert abs(e_aligned) < b / 6.0    # linear load all in contact: inside the middle third
    ds = runs["misaligned"][2]
    k, force = float(ds["mean_mesh_stiffness"][0]), float(ds["mean_mesh_force"][0])
    rigid = -k * 20e-6 * b / (12.0 * force)
    e = float(ds["mesh_load_centroid"][0]) - e_aligned
    assert 0.1 * abs(rigid) < abs(e) <= abs(rigid) and np.sign(e) == np.sign(rigid)


def test_response_quasi_static_limit_and_moment_line(runs):
    """Kind: invariant (docs/equations.md §2) and comparison with the point element. At 0.05 rpm the
    stiffness-weighted DTE of the 5-slice meshes reproduces the loaded STE lines (1e-6) and the
    total mesh forces have the point element's mean; at 3000 rpm the misaligned spur mesh
    changes the moment lines of its bearing B4 at its mesh order by more than 1 % relative
    to the aligned distributed mesh, while the aligned one stays within 5 % of the point element
    (no misalignment: only the tilting stiffness differs), and so does the dynamic excursion
    1 − min F(t)/W of the contact check on the mesh totals (observed 1.7 % and 0.2 %)."""
    case, stiffness, model = runs["sliced"]
    ds = _response(case, [0.05], model)
    lines = ds["mesh_order"].values
    for m, mesh in enumerate(ds["mesh"].values):
        ste = stiffness[str(mesh)]["ste_harmonic"]
        for n in range(0, 3):
            idx = int(np.flatnonzero(np.all(lines == ([n, 0] if m == 0 else [0, n]), axis=1))[0])
            got = complex(ds["dynamic_transmission_error"].values[0, m, idx])
            want = complex(ste.sel(order=float(n)))
            assert abs(got - want) <= 1e-6 * abs(complex(ste.sel(order=0.0))), (mesh, n)
    out, margin = {}, {}
    for key in ("point", "sliced", "misaligned"):
        case, _, model = runs[key]
        ds = _response(case, [3000.0], model)
        idx = int(np.flatnonzero(np.all(ds["mesh_order"].values == [1, 0], axis=1))[0])
        out[key] = ds["bearing_load"].sel(bearing="B4").values[0, 3:, idx]
        assert ds.sizes["mesh"] == 2
        margin[key] = ds["contact_margin"].values[0]
    ref = np.linalg.norm(out["sliced"])
    assert np.linalg.norm(out["misaligned"] - out["sliced"]) > 0.01 * ref
    assert np.linalg.norm(out["sliced"] - out["point"]) < 0.05 * np.linalg.norm(out["point"])
    # contact check on the per-mesh totals (sum of the slice forces): the dynamic excursion
    # 1 − min F/W of the aligned slices stays within 5 % of the point element's
    np.testing.assert_allclose(1.0 - margin["sliced"], 1.0 - margin["point"], rtol=0.05)


def test_misalignment_key_is_checked():
    """Kind: input check. ``meshes.<name>.misalignment`` needs slices ≥ 2 (a point carries no
    load distribution) and is refused with the analytic excitation (which has its own)."""
    raw = copy.deepcopy(load_yaml(DEFAULT_CONFIG_PATH))
    raw["meshes"]["spur"]["misalignment"] = 1e-5
    with pytest.raises(ConfigError, match=r"meshes\.spur\.misalignment.*slices"):
        prepare_study(raw, DEFAULT_CONFIG_PATH.parent)
    raw["meshes"]["spur"]["slices"] = 3
    raw["meshes"]["spur"]["excitation"] = {"method": "analytic"}
    raw["cases"]["realistic"]["meshes"]["spur"]["excitation"] = {"method": "analytic"}
    with pytest.raises(ConfigError, match="excitation.misalignment"):
        prepare_study(raw, DEFAULT_CONFIG_PATH.parent)


def test_modes_stage_sums_the_slice_energies(runs):
    """Kind: invariant (strain energy is additive over the slices, docs/modes.md §2). With 5
    slices per mesh the modes stage reports one energy ratio per mesh, ρ_j,m = Σ_s ρ_j,s, and
    the exact sum over all modes Σ_j ρ_j,m = Σ_s k̄_s D_s K̄⁺ D_sᵀ stays within 10 % of the point
    element's for the spur mesh (only the tilt stiffness is added); every mesh keeps a
    coverage ≤ 1 (1e-9)."""
    from pipeline.stages.modes import compute_modes

    out = {}
    for key in ("point", "sliced"):
        case, _, model = runs[key]
        out[key] = compute_modes(modes_slice(case, "955"), model,
                                 basis_of(case, "955", model))
    sliced, point = out["sliced"], out["point"]
    assert sliced.sizes["mesh"] == 2
    assert float(sliced["mesh_coverage"].max()) <= 1.0 + 1e-9
    total = {k: v["mesh_ratio_sum"].values / v["mesh_coverage"].values for k, v in out.items()}
    assert total["sliced"][0] == pytest.approx(total["point"][0], rel=0.1)
    n = min(sliced.sizes["mode"], point.sizes["mode"])
    assert not np.allclose(sliced["mesh_energy_ratio"].values[0, :n],
                           point["mesh_energy_ratio"].values[0, :n], rtol=1e-6)


def test_runout_sidebands_reach_the_slices():
    """Kind: comparison with the point element. Case ``designed`` (analytic STE with a 5 µm
    pinion runout: lines over one input-pinion revolution, sidebands fe1 ± j·f_input), spur
    mesh with 3 slices against the point element at 3000 rpm: the revolution lines of the
    model file are shared out to the slice rows (one path, response.mesh_lines → distribute),
    so the spur mesh's force and DTE totals at fe1 ± f_input, f_input and 2fe1 + f_input
    agree with the point element's to 2 % and 0.5 % (observed 0.7 % and 0.06 %: only the
    tilting stiffness differs), and these lines are excited (> 1e-3 of the fe1 line)."""
    res = {}
    for slices in (1, 3):
        raw = copy.deepcopy(load_yaml(DEFAULT_CONFIG_PATH))
        raw["meshes"]["spur"]["slices"] = slices
        case = prepare_study(raw, DEFAULT_CONFIG_PATH.parent).case("designed")
        _, model = _model(case)
        res[slices] = _response(case, [3000.0], model)
    ds = res[1]
    shafts = ds["shaft"].values.tolist()
    mo, so = ds["mesh_order"].values, ds["shaft_order"].values
    assert np.array_equal(mo, res[3]["mesh_order"].values)
    assert np.array_equal(so, res[3]["shaft_order"].values)

    def line(n, j):
        want = np.zeros(len(shafts))
        want[shafts.index("input")] = j
        return int(np.flatnonzero(np.all(mo == [n, 0], axis=1) & np.all(so == want, axis=1))[0])

    top = abs(complex(ds["mesh_force"].values[0, 0, line(1, 0)]))
    for n, j in ((1, 1), (1, -1), (0, 1), (2, 1)):
        i = line(n, j)
        point, sliced = (complex(res[s]["mesh_force"].values[0, 0, i]) for s in (1, 3))
        assert abs(point) > 1e-3 * top
        assert abs(sliced - point) <= 0.02 * abs(point), (n, j)
        point, sliced = (complex(res[s]["dynamic_transmission_error"].values[0, 0, i])
                         for s in (1, 3))
        assert abs(sliced - point) <= 0.005 * abs(point), (n, j)
