"""Exact JSON records of the finite-element model (:mod:`pipeline.fem.record`)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pipeline.config.load import DEFAULT_CONFIG_PATH, load_yaml
from pipeline.fem import assembly, record
from pipeline.study.cases import prepare_study
from pipeline.study.train import build_drive_train
from pipeline.study.train_spec import train_spec


def _train(slices=1):
    raw = load_yaml(DEFAULT_CONFIG_PATH)
    raw["meshes"]["spur"]["slices"] = slices
    case = prepare_study(raw, DEFAULT_CONFIG_PATH.parent).case("realistic")
    return build_drive_train(train_spec(case.config, case.name), {"spur": 8e8, "bevel": 7e8})


@pytest.mark.parametrize("slices", [1, 4])
def test_record_round_trip_is_exact(slices):
    """Kind: invariant. The default train (and one with a distributed mesh) through JSON text
    and back assembles to the same M, K, C and G bit for bit, and its mesh geometries have
    the same arrays: the model file can stand for the model."""
    built = _train(slices)
    text = record.dumps(built.model)
    back = record.loads(json.loads(json.dumps(text)))   # as an attribute string would be
    a, b = assembly.assemble(built.model), assembly.assemble(back)
    for name in ("mass", "stiffness", "damping", "mesh_vectors"):
        assert (getattr(a, name) != getattr(b, name)).nnz == 0, name
    for shaft in a.gyroscopic:
        assert (a.gyroscopic[shaft] != b.gyroscopic[shaft]).nnz == 0
    np.testing.assert_array_equal(a.mesh_stiffness, b.mesh_stiffness)
    geo = record.loads(record.dumps(dict(built.mesh_geometry)))
    for name, g in built.mesh_geometry.items():
        np.testing.assert_array_equal(geo[name].vector, g.vector)
        assert geo[name].ratio == g.ratio
    assert back.nodes == built.model.nodes and back.shafts == built.model.shafts


def test_record_refuses_unknown_types():
    """Kind: bad input. A record names only the model's own dataclasses."""
    with pytest.raises(record.RecordError, match="unknown type"):
        record.loads('{"__type__": "Popen", "args": "rm"}')
    with pytest.raises(record.RecordError, match="no record"):
        record.dumps(object())
