"""Coast-flank loading (issue #11, item 2): the input torque opposes the rotation, the coast
flanks carry the load, and every mesh stays in compression.

Reference (closed form, statics): in a serial train each shaft's torque balance about its own
axis fixes the mean mesh force, W = T_driver / lever (base radius r_b1 for the spur pair, mean
cone radius rm₁ for the bevel pair), on whichever flank is loaded; so the coast study's mean
mesh forces equal the drive study's (1e-9 relative), positive. Before the fix the coast mesh
force was −18,733 N on the default spur mesh (tension) while the response used +W.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from pipeline.config.errors import ConfigError
from pipeline.config.load import DEFAULT_CONFIG_PATH
from pipeline.fem import assembly
from pipeline.stages.model import MeshLoadError, compute_model, solve_static
from pipeline.stages.response import compute_response
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import response_slice, ste_slice
from pipeline.study.train import build_drive_train
from pipeline.study.train_spec import train_spec

from support import basis_of, default_config


def _study(config):
    return prepare_study(config, DEFAULT_CONFIG_PATH.parent)


def _coast(config):
    out = copy.deepcopy(config)
    for mesh in out["meshes"].values():
        mesh["flank"] = "coast"
    return out


def _model(config, case_name="optimal", label="955"):
    case = _study(config).case(case_name)
    stiffness = {m: compute_stiffness(compute_ste(ste_slice(case, m, label)))
                 for m in case.meshes}
    return case, compute_model(case.config, stiffness, case.torque(label), case.name)


@pytest.fixture(scope="module")
def drive_and_coast():
    base = default_config()
    base["solver"]["harmonics"] = 3
    return _model(base), _model(_coast(base))


def test_coast_mesh_forces_are_compressive_and_equal_to_drive(drive_and_coast):
    (_, drive), (_, coast) = drive_and_coast
    wd = drive["mean_mesh_force"].values
    wc = coast["mean_mesh_force"].values
    assert np.all(wc > 0), wc
    np.testing.assert_allclose(wc, wd, rtol=1e-9)


def test_coast_response_mean_mesh_force_is_the_static_one(drive_and_coast):
    """The response's 0 Hz mesh-force line equals the model stage's static mean force."""
    _, (case, coast) = drive_and_coast
    piece = response_slice(case, "955", case.speed_blocks[0].name)
    piece["block"] = {"name": "test", "values": [6000.0]}
    ds = compute_response(piece, coast, basis_of(case, "955", coast))
    zero = int(np.flatnonzero(ds["frequency"].values[0] == 0)[0])
    mean = ds["mesh_force"].values[0, :, zero].real
    np.testing.assert_allclose(mean, coast["mean_mesh_force"].values, rtol=1e-6)


def test_mixed_flanks_are_refused():
    config = default_config()
    config["meshes"]["bevel"]["flank"] = "coast"
    with pytest.raises(ConfigError, match=r"meshes\.bevel\.flank"):
        _study(config)


def test_a_mesh_in_tension_is_refused():
    """The static check names the mesh whose mean force k̄ D q is not a compression (here the
    rotation sense is flipped behind the model's back: the torque then opens the flanks)."""
    config = default_config()
    case = _study(config).case("optimal")
    built = build_drive_train(train_spec(case.config, case.name), {"spur": 8e8, "bevel": 7e8})
    flipped = type(built)(built.model, built.mesh_geometry, built.drive_sense, built.input_node,
                          built.output_node, -built.load_sense)
    matrices = assembly.assemble(built.model)
    with pytest.raises(MeshLoadError, match="mesh 'spur'"):
        solve_static(flipped, matrices, 955.0)
