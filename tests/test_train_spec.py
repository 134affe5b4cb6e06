"""The typed drive-train spec (:mod:`pipeline.study.train_spec`, issue #12): the case
configuration read once into frozen dataclasses in SI, and the drive train built from it."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.fem import assembly
from pipeline.study.cases import prepare_study
from pipeline.study.slices import model_slice
from pipeline.study.train import build_drive_train
from pipeline.study.train_spec import train_spec

from support import default_config

#: nominal mean mesh stiffnesses k̄ [N/m] of the figures below
STIFFNESS = {"spur": 8e8, "bevel": 7e8}

#: The default study's ``optimal`` drive train at :data:`STIFFNESS`, computed with the
#: dict-reading builder before the spec (commit 2831ed1): total mass (rigid translation along
#: X, uᵀ M u) [kg], trace of M [kg, kg·m²] and trace of K̄ [N/m, N·m/rad].
HEAD_TOTAL_MASS = 51.92937040310669
HEAD_TRACE_M = 141.62359452082995
HEAD_TRACE_K = 3530416457035.3877


def _case(config=None, name="optimal"):
    raw = load_yaml(DEFAULT_CONFIG_PATH) if config is None else config
    return prepare_study(raw, DEFAULT_CONFIG_PATH.parent).case(name)


@pytest.fixture(scope="module")
def default():
    case = _case()
    return case, train_spec(case.config, case.name)


def test_angles_are_radians_of_the_configured_degrees(default):
    """Kind: closed form, exact (==): every gear angle of the spec is radians(θ_deg) of the
    validated config (the schema's default where the study gives none: helix 0° here)."""
    case, spec = default
    for gear in spec.gears:
        entry = case.config["gears"][gear.name]
        assert gear.pressure_angle == math.radians(entry["pressure_angle_deg"])
        assert gear.helix_angle == math.radians(entry["helix_angle_deg"])
        assert gear.spiral_angle == math.radians(entry["spiral_angle_deg"])
    assert spec.gear("bevel_pinion").spiral_angle == math.radians(30.0)
    assert spec.gear("spur_pinion").pressure_angle == math.radians(20.0)
    assert spec.gear("spur_pinion").hand is None and spec.gear("bevel_pinion").hand == "left"
    assert spec.gear("spur_pinion").mass is None  # not given: from the geometry
    assert spec.mesh("bevel").shaft_angle == pytest.approx(math.pi / 2, abs=1e-9)
    assert spec.mesh("spur").shaft_angle is None


def test_spec_is_frozen(default):
    """Kind: invariant: no field of the spec can be assigned, and the bearing matrices are
    read-only arrays."""
    _, spec = default
    for part, field in ((spec, "meshes"), (spec.gear("spur_pinion"), "teeth"),
                        (spec.mesh("spur"), "damping_ratio"), (spec.shafts[0], "axis"),
                        (spec.operating, "rotation"), (spec.bearings[0], "stiffness")):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(part, field, None)
    with pytest.raises(ValueError, match="read-only"):
        spec.bearings[0].stiffness[0, 0] = 1.0
    assert isinstance(spec.gears, tuple) and isinstance(spec.shafts[0].sections, tuple)


def test_mesh_damping_ratio_follows_the_study_ratio_unless_the_mesh_gives_one():
    """Kind: closed form, exact: ζ_m = ``damping.mesh_ratio`` for a mesh without its own
    ``damping_ratio`` (the schema's 0.05 in the default study), the mesh's own otherwise."""
    spec = train_spec(_case().config)
    assert [m.damping_ratio for m in spec.meshes] == [0.05, 0.05]
    config = default_config()
    config["damping"]["mesh_ratio"] = 0.03
    config["meshes"]["spur"]["damping_ratio"] = 0.07
    spec = train_spec(_case(config).config)
    assert spec.mesh("spur").damping_ratio == 0.07
    assert spec.mesh("bevel").damping_ratio == 0.03


def test_the_model_slice_gives_the_same_spec(default):
    """Kind: second method, exact: the spec of the model stage's slice (after its JSON round
    trip) equals the spec of the whole case configuration."""
    case, spec = default
    piece = json.loads(json.dumps(model_slice(case, case.torque_labels[0])))
    other = train_spec(piece["case_config"], piece["case"])
    for name in ("shafts", "gears", "disks", "inertias", "meshes", "operating", "case"):
        assert getattr(other, name) == getattr(spec, name), name
    for a, b in zip((*spec.bearings, *spec.couplings), (*other.bearings, *other.couplings),
                    strict=True):
        assert (a.name, a.shaft, a.station, a.to) == (b.name, b.shaft, b.station, b.to)
        np.testing.assert_array_equal(a.stiffness, b.stiffness)
        np.testing.assert_array_equal(a.damping, b.damping)


def test_drive_train_from_the_spec_keeps_mass_and_stiffness(default):
    """Kind: second method (rel 1e-12): the total mass uᵀ M u of a rigid translation along X,
    the traces of M and K̄ of the default train built from the spec equal the figures of the
    dict-reading builder before it (:data:`HEAD_TOTAL_MASS` …); and, closed form, the total
    mass is the shafts' Σ ρ π (D_o² − D_i²)/4 L plus the gear bodies' masses."""
    _, spec = default
    model = build_drive_train(spec, STIFFNESS).model
    mass, stiffness = assembly.mass_matrix(model), assembly.stiffness_matrix(model)
    ux = (assembly.dof_table(model).dof == "u").astype(float)
    total = float(ux @ (mass @ ux))
    assert total == pytest.approx(HEAD_TOTAL_MASS, rel=1e-12)
    assert mass.diagonal().sum() == pytest.approx(HEAD_TRACE_M, rel=1e-12)
    assert stiffness.diagonal().sum() == pytest.approx(HEAD_TRACE_K, rel=1e-12)
    shafts = sum(s.material.density * math.pi * (c.outer_diameter**2 - c.inner_diameter**2)
                 / 4 * c.length for s in spec.shafts for c in s.sections)
    assert total == pytest.approx(shafts + sum(d.mass for d in model.disks), rel=1e-12)
