"""Invariant: a mirror-image study gives mirrored results.

Reflecting the whole train in the XZ plane (Y → −Y for every origin and axis, helix and spiral
hands swapped, the input turning the other way) is a symmetry of the equations of motion:
forces are polar vectors (Fx, Fy, Fz) → (Fx, −Fy, Fz), moments and spins axial vectors
(Mx, My, Mz) → (−Mx, My, −Mz). With gyroscopic terms on, the shaft spins must follow the drive
sense for the symmetry to hold (issue #11, item 1: before the fix the mirror differed by
3.5–18 % at 955 N·m, 6000 rpm, case realistic). Tolerance 1e-9 of the largest dynamic load
of the speed (and of the largest mean load for the 0 Hz line): round-off of two assemblies.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from pipeline.config.load import DEFAULT_CONFIG_PATH
from pipeline.stages.model import compute_model
from pipeline.stages.modes import compute_modes
from pipeline.stages.response import compute_response
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.slices import modes_slice, response_slice, ste_slice

from support import basis_of, default_config

MIRROR = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])   # Fx Fy Fz Mx My Mz
SWAP = {"left": "right", "right": "left", "none": "none"}


def mirrored(config: dict) -> dict:
    out = copy.deepcopy(config)
    for shaft in out["shafts"].values():
        for key in ("origin", "axis"):
            shaft[key] = [shaft[key][0], -shaft[key][1], shaft[key][2]]
    for gear in out["gears"].values():
        if "hand" in gear:
            gear["hand"] = SWAP[gear["hand"]]
    rotation = out["operating"].get("rotation", "positive")
    out["operating"]["rotation"] = "negative" if rotation == "positive" else "positive"
    return out


def _run(config: dict, case_name: str, speeds):
    study = prepare_study(config, DEFAULT_CONFIG_PATH.parent)
    case = study.case(case_name)
    label = case.torque_labels[-1]
    stiffness = {m: compute_stiffness(compute_ste(ste_slice(case, m, label)))
                 for m in case.meshes}
    model = compute_model(case.config, stiffness, case.torque(label), case.name)
    piece = response_slice(case, label, case.speed_blocks[0].name)
    piece["block"] = {"name": "test", "values": list(speeds)}
    basis = basis_of(case, label, model)
    modes = compute_modes(modes_slice(case, label), model, basis)
    return model, modes, compute_response(piece, model, basis)


@pytest.fixture(scope="module")
def pair():
    base = default_config()
    base["solver"]["harmonics"] = 4
    base["modal"] = {"max_frequency": 20000.0,
                     "campbell_speeds_rpm": [0.0, 2000.0, 4000.0, 6000.0, 7000.0]}
    speeds = [4500.0, 6000.0]
    return _run(base, "realistic", speeds), _run(mirrored(base), "realistic", speeds)


def test_mirrored_bearing_loads_at_every_line(pair):
    """Every line of every bearing: mirrored study = mirror of the study, gyroscopic terms on."""
    (_, _, a), (_, _, b) = pair
    assert a.attrs["solver"] == b.attrs["solver"]
    la = a["bearing_load"].values                      # (speed, bearing, component, line)
    lb = b["bearing_load"].values
    dynamic = a["frequency"].values > 0                # (speed, line)
    scale = np.where(dynamic[:, None, None, :],
                     np.abs(np.where(dynamic[:, None, None, :], la, 0)).max(axis=(1, 2, 3),
                                                                            keepdims=True),
                     np.abs(la).max(axis=(1, 2, 3), keepdims=True))
    err = np.abs(lb - MIRROR[None, None, :, None] * la) / scale
    assert err.max() < 1e-9, err.max()
    np.testing.assert_allclose(b["dynamic_transmission_error"].values,
                               a["dynamic_transmission_error"].values,
                               atol=1e-9 * np.abs(a["dynamic_transmission_error"].values).max())


def test_mirrored_static_loads_and_campbell(pair):
    """The model stage's mean bearing loads mirror; the Campbell diagram (gyroscopic) and the
    critical-speed table are the same."""
    (ma, da, _), (mb, db, _) = pair
    la, lb = ma["mean_bearing_load"].values, mb["mean_bearing_load"].values
    np.testing.assert_allclose(lb, MIRROR[None] * la, atol=1e-9 * np.abs(la).max())
    fa, fb = da["natural_frequency"].values, db["natural_frequency"].values
    np.testing.assert_allclose(fb, fa, rtol=1e-9)
    assert (da["whirl"].values == db["whirl"].values).all()
