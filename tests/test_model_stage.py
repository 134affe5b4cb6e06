"""The model stage on the default study: equilibrium, torque flow, mesh loads, file content."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.io import read_dataset
from pipeline.stages.model import compute_model
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import ste_slice


@pytest.fixture(scope="module")
def study():
    return prepare_study(load_yaml(DEFAULT_CONFIG_PATH),
                             DEFAULT_CONFIG_PATH.parent)


@pytest.fixture(scope="module")
def models(study):
    case = study.case("realistic")
    out = {}
    for label in case.torque_labels:
        stiffness = {m: compute_stiffness(compute_ste(ste_slice(case, m, label)))
                     for m in case.meshes}
        out[label] = (case.torque(label), compute_model(case.config, stiffness,
                                                        case.torque(label), case.name))
    return out


def _matrix(ds, name):
    n = ds.sizes["dof"]
    return sp.coo_matrix((ds[f"{name}_value"].values, (ds[f"{name}_row"].values,
                                                       ds[f"{name}_col"].values)),
                         shape=(n, n)).tocsr()


def test_static_equilibrium_at_every_torque(models):
    """Equilibrium: the housing reactions (minus the bearing loads) balance the input and
    output torques, forces and moments about the origin, to 1e-8 of the largest term."""
    for torque, ds in models.values():
        pos = ds["dof_position"].values.reshape(-1, 6, 3)[:, 0, :]
        axis = {s: None for s in ds["shaft"].values}
        for s in axis:
            idx = np.flatnonzero(ds["dof_shaft"].values.reshape(-1, 6)[:, 0] == s)
            vec = pos[idx[-1]] - pos[idx[0]]
            axis[s] = vec / np.linalg.norm(vec)
        shaft_of = ds["dof_shaft"].values.reshape(-1, 6)[:, 0]
        sense = 1.0  # default study: input shaft turns positively
        t_in = sense * torque * axis[shaft_of[int(ds["input_node"])]]
        t_out = float(ds["output_torque"]) * axis[shaft_of[int(ds["output_node"])]]
        loads = ds["mean_bearing_load"].values
        nodes = ds["bearing_nodes"].values[:, 0]
        force = -loads[:, :3].sum(axis=0)
        moment = t_in + t_out - loads[:, 3:].sum(axis=0) - np.cross(pos[nodes], loads[:, :3]).sum(
            axis=0)
        scale = np.abs(loads).max()
        assert np.abs(force).max() < 1e-8 * scale
        assert np.abs(moment).max() < 1e-8 * scale


def test_output_torque_is_input_times_ratio(models):
    """Equilibrium without losses: |T_out| = T_in (z2/z1)(z4/z3) = T_in · 65/31 · 71/23."""
    for torque, ds in models.values():
        assert abs(float(ds["output_torque"])) == pytest.approx(torque * 65 / 31 * 71 / 23,
                                                                 rel=1e-9)


def test_mesh_load_is_torque_over_radius(models):
    """Equilibrium: k̄ D q = T₁ / r (r_b1 spur, rm₁ bevel), the normal load of the STE stage."""
    for torque, ds in models.values():
        expected = np.array([torque / float(ds["measuring_radius"][0]),
                             torque * 65 / 31 / float(ds["measuring_radius"][1])])
        np.testing.assert_allclose(ds["mean_mesh_force"].values, expected, rtol=1e-9)
        np.testing.assert_allclose(ds["normal_load"].values, expected, rtol=1e-12)


def test_speed_ratios_and_kinematic_mode(models):
    """Kinematics: the intermediate shaft turns at −31/65 and the output at 31/65 · 23/71
    (sign from the bevel geometry) of the input speed; D annihilates the kinematic mode."""
    _, ds = models["955"]
    ratio = dict(zip(ds["shaft"].values, ds["shaft_speed_ratio"].values, strict=True))
    assert ratio["input"] == pytest.approx(1.0)
    assert ratio["intermediate"] == pytest.approx(-31 / 65, rel=1e-9)
    assert abs(ratio["output"]) == pytest.approx(31 / 65 * 23 / 71, rel=1e-9)
    phi = ds["kinematic_mode"].values.reshape(-1, 6)
    for m in range(ds.sizes["mesh"]):
        nodes = ds["mesh_nodes"].values[m]
        q = np.concatenate([phi[nodes[0]], phi[nodes[1]]])
        assert abs(ds["mesh_vector"].values[m] @ q) < 1e-12 * np.abs(phi).max()


def test_matrices_symmetry_and_stored_stiffness(models):
    """M and K are symmetric, each G_s skew-symmetric; the stored mean mesh stiffness is the
    stiffness stage's."""
    _, ds = models["955"]
    for name in ("mass", "stiffness", "damping"):
        a = _matrix(ds, name)
        assert abs(a - a.T).max() <= 1e-12 * abs(a).max()
    n = ds.sizes["dof"]
    for s in range(ds.sizes["shaft"]):
        pick = ds["gyroscopic_shaft"].values == s
        g = sp.coo_matrix((ds["gyroscopic_value"].values[pick],
                           (ds["gyroscopic_row"].values[pick], ds["gyroscopic_col"].values[pick])),
                          shape=(n, n)).tocsr()
        assert g.nnz > 0 and abs(g + g.T).max() <= 1e-12 * abs(g).max()
    np.testing.assert_allclose(ds["mean_mesh_stiffness"].values, [8.0e8, 7.0e8], rtol=1e-9)
    assert complex(ds["mesh_stiffness_harmonic"].sel(mesh="bevel", order=1.0)) == \
        pytest.approx(-0.2j * 7.0e8)


def test_model_file_from_the_workflow(small_run):
    """The workflow writes one model file per case and torque, and a figure per case."""
    ds = read_dataset(small_run / "results/optimal/model/T955.nc")
    assert ds.sizes["bearing"] == 8 and ds.sizes["mesh"] == 2
    assert (small_run / "results/optimal/model/drivetrain.png").stat().st_size > 10_000


def test_gear_bodies_closed_form():
    """Closed form (uniform annulus, Ip = m(R_o² + R_i²)/2): the default study's spur pinion
    body runs from its root diameter m z − 2.5 m to the bore over the face width; the bevel
    pinion's from the mean root diameter d_m1 − 2.5 m_mn at the mean point (R_m = R_e − b/2,
    d_m1 = 2 R_m sin δ₁, m_mn = m_et R_m/R_e cos β_m, Σ = 90°), all by hand here."""
    import math

    from pipeline.study.train import bevel_gear_body, gear_body
    from pipeline.study.train_spec import train_spec

    study = prepare_study(load_yaml(DEFAULT_CONFIG_PATH),
                              DEFAULT_CONFIG_PATH.parent)
    conf = study.case("optimal").config
    gears, steel = conf["gears"], conf["materials"]["steel"]
    rho = steel["density"]

    def annulus(b, d_o, d_i):
        mass = rho * math.pi * (d_o**2 - d_i**2) / 4 * b
        return mass, mass * (d_o**2 + d_i**2) / 8

    g = gears["spur_pinion"]
    m, z, b = g["module"], g["teeth"], g["face_width"]
    mass, ip = annulus(b, m * z - 2.5 * m, g["bore_diameter"])
    spec = train_spec(conf, "optimal")
    got = gear_body(spec.gear("spur_pinion"))
    assert got[0] == pytest.approx(mass, rel=1e-12) and got[1] == pytest.approx(ip, rel=1e-12)

    p, w = gears["bevel_pinion"], gears["bevel_wheel"]
    m_et, b = p["module"], p["face_width"]
    delta1 = math.atan(p["teeth"] / w["teeth"])  # Σ = 90°
    r_e = m_et * p["teeth"] / (2 * math.sin(delta1))
    r_m = r_e - b / 2
    m_mn = m_et * r_m / r_e * math.cos(math.radians(p["spiral_angle_deg"]))
    mass, ip = annulus(b, 2 * r_m * math.sin(delta1) - 2.5 * m_mn, p["bore_diameter"])
    got = bevel_gear_body(spec.gear("bevel_pinion"), spec.gear("bevel_wheel"), math.pi / 2,
                          is_pinion=True)
    assert got[0] == pytest.approx(mass, rel=1e-12) and got[1] == pytest.approx(ip, rel=1e-12)
