"""One static solve and rigid-mode convention (pipeline.fem.static.solve_static, docs/solvers.md
§2.4): the model stage's static displacement is the M-orthogonal solution, and any other
solution of K̄ q = F (the identity metric, Nᵀ q = 0) differs from it by a multiple of the
kinematic mode only, which strains nothing."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.config.load import DEFAULT_CONFIG_PATH
from pipeline.dynamics.model import static_pinv
from pipeline.fem import assembly, static
from pipeline.stages.model import solve_static as stage_static
from pipeline.study.cases import prepare_study
from pipeline.study.train import build_drive_train
from pipeline.study.train_spec import train_spec

from support import default_config


@pytest.fixture(scope="module")
def train():
    """The default study's drive train (case optimal, mean mesh stiffnesses of the order of
    the stiffness stage's) with its matrices and the model stage's static solution at 955 N·m."""
    case = prepare_study(default_config(), DEFAULT_CONFIG_PATH.parent).case("optimal")
    built = build_drive_train(train_spec(case.config, case.name), {"spur": 8e8, "bevel": 7e8})
    matrices = assembly.assemble(built.model)
    return built, matrices, stage_static(built, matrices, 955.0)


def _m_orthogonal(built, matrices):
    model = built.model
    basis = static.rigid_modes(matrices.stiffness, expected=None, dofs=matrices.dofs,
                               model=model)
    load, _ = static.balanced_torque_load(model, basis, built.input_node,
                                          built.input_torque(955.0), built.output_node)
    load = load + static.gap_load(model)
    q = static.solve_static(matrices.stiffness, load, basis=basis, mass=matrices.mass)
    return q, basis, load


def test_the_conventions_differ_by_a_kinematic_rigid_spin(train):
    """Kind: invariant, tolerance 1e-10 relative. The model stage's q is the M-orthogonal
    solution q_M ((M N)ᵀ q_M = 0, exactly); the identity-metric solution q (Nᵀ q = 0) solves
    K q = F as well; q_M − q = α N (a multiple of the kinematic mode, residual of the
    projection ≤ 1e-10 |q|), and the mesh forces k̄ D q and the bearing loads K_B q are the
    same (D and K_B annihilate N)."""
    built, matrices, sol = train
    q_m, basis, load = _m_orthogonal(built, matrices)
    np.testing.assert_array_equal(sol.displacement, q_m)
    q = static.solve_static(matrices.stiffness, load, basis=basis)
    scale = np.linalg.norm(q)
    mn = np.asarray(matrices.mass @ basis)
    assert np.abs(mn.T @ q_m).max() <= 1e-10 * np.linalg.norm(mn) * scale
    residual = matrices.stiffness @ q_m - load
    assert np.linalg.norm(residual) <= 1e-10 * np.linalg.norm(load)
    diff = q_m - q
    rigid_part = basis @ (basis.T @ diff)
    assert np.linalg.norm(diff - rigid_part) <= 1e-10 * scale
    model = built.model
    np.testing.assert_allclose(static.mesh_forces(model, q_m), sol.mesh_force, rtol=1e-10)
    fb = static.bearing_loads(model, q_m)
    np.testing.assert_allclose(fb, sol.bearing_load, rtol=0,
                               atol=1e-10 * np.abs(sol.bearing_load).max())


def test_the_dynamic_pseudo_inverse_is_the_one_static_solve(train):
    """Kind: invariant (exact). K̄⁺ of the dynamic solvers (static_pinv) is solve_static with
    the mass matrix, bit for bit; without the mass the identity metric gives Nᵀ q = 0."""
    built, matrices, _ = train
    q_m, basis, load = _m_orthogonal(built, matrices)
    np.testing.assert_array_equal(static_pinv(matrices, load, basis), q_m)
    q_i = static.solve_static(matrices.stiffness, load, basis=basis)
    assert np.abs(basis.T @ q_i).max() <= 1e-10 * np.linalg.norm(q_i)
    assert np.abs(basis.T @ q_m).max() > 1e-6 * np.linalg.norm(q_m)   # the metrics differ
