"""The large-gearbox generator (benchmarks/large_gearbox.py) at small size: the study
validates and runs through every computing stage with the torque flow of a series train."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from pipeline.stages.model import compute_model
from pipeline.stages.modes import compute_modes
from pipeline.stages.response import compute_response
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import modes_slice, response_slice, ste_slice
from pipeline.study.train import build_drive_train
from pipeline.study.train_spec import train_spec

from support import REPO, basis_of

sys.path.insert(0, str(REPO / "benchmarks"))

from large_gearbox import (  # noqa: E402
    HELIX_ANGLE_DEG,
    MODULE,
    PRESSURE_ANGLE_DEG,
    large_gearbox,
    main,
    stage_teeth,
)

STAGES, TORQUE = 3, 400.0


@pytest.fixture(scope="module")
def chain():
    config = large_gearbox(STAGES, elements_per_shaft=8, speeds=3, torque=TORQUE,
                           speed_range_rpm=(1500.0, 2500.0))
    case = prepare_study(config, REPO).case("base")
    label = case.torque_labels[0]
    stiffness = {m: compute_stiffness(compute_ste(ste_slice(case, m, label)))
                 for m in case.meshes}
    model = compute_model(case.config, stiffness, case.torque(label), case.name)
    basis = basis_of(case, label, model)
    modes = compute_modes(modes_slice(case, label), model, basis)
    response = compute_response(response_slice(case, label, "sweep"), model, basis)
    return config, model, modes, response


def test_full_size_study_is_large():
    """The default generated study has ≥ 10 shafts, ≥ 8 meshes and ≥ 5,000 DoF (the model
    stage's finite-element drive train, 6 DoF per node)."""
    config = large_gearbox()
    assert len(config["shafts"]) >= 10 and len(config["meshes"]) >= 8
    case = prepare_study(config, REPO).case("base")
    built = build_drive_train(train_spec(case.config, case.name),
                              {m: 6.0e8 for m in case.meshes})
    assert built.model.n_dof >= 5000


def test_static_mesh_forces_follow_the_torque_flow(chain):
    """Invariant (equilibrium of a lossless series train, closed form): each mesh carries
    W = T_driver / r_b1 along its transverse line of action, with T_driver the input torque
    times the ratios z_driven/z_driver of the stages before it and r_b1 = z₁ m_n cos α_t /
    (2 cos β), tan α_t = tan α_n / cos β (ISO 21771), to 1e-6; the output reaction balances
    the input through the whole ratio (1e-9)."""
    _, model, _, _ = chain
    alpha_n = math.radians(PRESSURE_ANGLE_DEG)
    torque = TORQUE
    for i, (z1, z2) in enumerate(stage_teeth(STAGES)):
        beta = math.radians(HELIX_ANGLE_DEG) if i % 2 else 0.0
        alpha_t = math.atan(math.tan(alpha_n) / math.cos(beta))
        base_radius = z1 * MODULE * math.cos(alpha_t) / (2 * math.cos(beta))
        force = float(model["mean_mesh_force"].sel(mesh=f"m{i:02d}"))
        assert force == pytest.approx(torque / base_radius, rel=1e-6), i
        torque *= z2 / z1
    assert abs(float(model["output_torque"])) == pytest.approx(torque, rel=1e-9)


def test_bearings_balance_the_train_and_the_response_mean(chain):
    """Invariants: only torques load the train, so the static bearing forces sum to zero
    (1e-9 of the largest; the couplings, listed with the bearings, are internal); the
    response's 0 Hz line reproduces the static bearing loads (the mean, 1e-6); the shafts
    turn at the kinematic ratios Π (−z_driver/z_driven) (1e-9); the modes stage finds the
    one rigid kinematic mode."""
    config, model, modes, response = chain
    static = model["mean_bearing_load"].values
    grounded = np.isin(model["bearing"].values, list(config["bearings"]))  # not the couplings
    assert grounded.sum() == 2 * (STAGES + 3)
    np.testing.assert_allclose(static[grounded, :3].sum(axis=0), 0.0,
                               atol=1e-9 * np.abs(static).max())
    zero = np.all(response["mesh_order"].values == 0.0, axis=1)
    assert zero.sum() == 1 and np.all(response["frequency"].values[:, zero] == 0.0)
    line = int(np.flatnonzero(zero)[0])
    mean = response["bearing_load"].values[:, :, :, line].real
    np.testing.assert_allclose(mean, np.broadcast_to(static, mean.shape),
                               atol=1e-6 * np.abs(static).max())
    ratios = dict(zip(model["shaft"].values.tolist(),
                      model["shaft_speed_ratio"].values.tolist(), strict=True))
    speed = 1.0
    for i, (z1, z2) in enumerate(stage_teeth(STAGES)):
        speed *= -z1 / z2                    # external pairs on parallel axes reverse the spin
        assert ratios[f"s{i + 1:02d}"] == pytest.approx(speed, rel=1e-9)
    assert ratios["rotor_shaft"] == pytest.approx(speed, rel=1e-9)
    assert modes.sizes["rigid_mode"] == 1


def test_cli_writes_a_study_that_validates(tmp_path: Path):
    """The command line writes the same mapping as the function (YAML round trip)."""
    path = tmp_path / "study.yaml"
    assert main(["--stages", "2", "--elements-per-shaft", "6", "--speeds", "4",
                 "--output", str(path)]) == 0
    written = yaml.safe_load(path.read_text(encoding="utf-8"))
    assert written == large_gearbox(2, 6, 4)
    prepare_study(written, tmp_path)


def test_committed_example_is_the_generated_study():
    """Consistency: examples/large/study.yaml is the generator's default output (regenerate
    it with the command in examples/large/README.md after changing the generator)."""
    path = REPO / "examples" / "large" / "study.yaml"
    assert yaml.safe_load(path.read_text(encoding="utf-8")) == large_gearbox()
