"""Distributed mesh rows from the tooth contact through the stages (issue #11 item 8): a
helical variant of the default study's ``designed`` case (spur pair made helical, β = 15°,
ε_β ≈ 0.98, analytic STE, ``meshes.spur.slices: 5``)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_mirror import MIRROR, mirrored

from pipeline.config.load import DEFAULT_CONFIG_PATH
from pipeline.stages.model import compute_model
from pipeline.stages.response import compute_response
from pipeline.stages.ste import compute_ste
from pipeline.stages.stiffness import compute_stiffness
from pipeline.study.cases import prepare_study
from pipeline.study.layout import helix_sense, shaft_spin_senses
from pipeline.study.slices import response_slice, ste_slice
from pipeline.study.train import build_drive_train
from pipeline.study.train_spec import train_spec

from support import basis_of, default_config

FACE_VARS = ["face_stiffness", "face_load", "face_position"]


def helical(slices=5, misalignment=0.0, hands=("right", "left"), rotation="positive"):
    c = default_config()
    for gear, hand in zip(("spur_pinion", "spur_wheel"), hands, strict=True):
        c["gears"][gear].update(kind="helical", helix_angle_deg=15.0, hand=hand,
                                module=0.0035 * math.cos(math.radians(15.0)))  # same centres
    c["meshes"]["spur"]["slices"] = slices
    spur = c["cases"]["designed"]["meshes"]["spur"]["excitation"]
    spur["modifications"]["driver"].pop("runout")       # one mesh period: a quick STE
    spur["misalignment"] = misalignment
    c["operating"]["rotation"] = rotation
    c["ste"]["points_per_period"] = 64
    return c


def run(config, speeds=(3000.0,), uniform=False):
    case = prepare_study(config, DEFAULT_CONFIG_PATH.parent).case("designed")
    label = case.torque_labels[-1]
    stiffness = {m: compute_stiffness(compute_ste(ste_slice(case, m, label)))
                 for m in case.meshes}
    if uniform:   # the same mesh with uniform shares of its lines (no face data)
        stiffness = {m: ds.drop_vars(FACE_VARS, errors="ignore") for m, ds in stiffness.items()}
    model = compute_model(case.config, stiffness, case.torque(label), case.name)
    piece = response_slice(case, label, case.speed_blocks[0].name)
    piece["block"] = {"name": "test", "values": list(speeds)}
    return case, stiffness, model, compute_response(piece, model, basis_of(case, label, model))


@pytest.fixture(scope="module")
def runs():
    return {"face": run(helical()), "uniform": run(helical(), uniform=True),
            "mirror": run(mirrored(helical()))}


def test_spin_senses_agree_with_the_mesh_vectors():
    """Kind: second method. The shaft spin senses from the rolling kinematics of the config
    (:func:`pipeline.study.layout.shaft_spin_senses`: pitch cylinders and cones rolling without
    slip) equal those the model stage derives from the mesh vectors (``drive_sense``) on the
    default study, its mirror image and the helical variant with the input reversed."""
    for config in (default_config(), mirrored(default_config()),
                   helical(rotation="negative")):
        case = prepare_study(config, DEFAULT_CONFIG_PATH.parent).case("optimal")
        built = build_drive_train(train_spec(case.config, case.name), {"spur": 8e8, "bevel": 7e8})
        assert shaft_spin_senses(case.config) == built.drive_sense


@pytest.mark.parametrize("hands, rotation", [(("right", "left"), "positive"),
                                             (("left", "right"), "positive"),
                                             (("right", "left"), "negative")])
def test_helix_sense_matches_the_mesh_normal(hands, rotation):
    """Kind: second method. The face end the contact lines sweep towards (the ste stage's
    ``helix_sense`` = hand × spin sense, a right-hand helix advancing along a₁ as it turns
    positively) against the finite-element mesh normal: the contact lines of a helical mesh
    lie in the plane of action perpendicular to the force direction w, and the contact
    travels along w's transverse part, so a section at +y is ahead in the cycle exactly when
    w·a₁ < 0 (helix_sense = −sign(w·a₁)); for both hands and both input senses."""
    config = helical(hands=hands, rotation=rotation)
    case = prepare_study(config, DEFAULT_CONFIG_PATH.parent).case("designed")
    built = build_drive_train(train_spec(case.config, case.name), {"spur": 8e8, "bevel": 7e8})
    geo = built.mesh_geometry["spur"]
    a1 = np.asarray(case.config["shafts"]["input"]["axis"], float)
    sense = helix_sense(case.config, case.config["meshes"]["spur"])
    assert sense == -int(np.sign(geo.direction @ a1))
    assert ste_slice(case, "spur", case.torque_labels[0])["helix_sense"] == sense


def test_rows_keep_the_mesh_and_misalignment_moves_the_load(runs):
    """Kind: invariant and closed-form sign. The rows' stiffness lines sum to the mesh's
    (1e-12 of k̄), their mean tooth-contact loads to the normal load (1e-9), their static
    separations have zero stiffness-weighted mean; a misalignment f_ma = +20 µm (the +a₁
    end separated) moves the static load centroid towards −a₁ and −20 µm towards +a₁, by
    more than 1 mm (observed −3.05 and +1.16 mm against −0.97 mm aligned: the helix itself
    shifts the aligned centroid), and the model logs the open slices if any."""
    _, _, model, _ = runs["face"]
    rows = model["mesh_row_mesh"].values == 0
    k = model["mesh_row_stiffness_harmonic"].values[rows].sum(axis=0)
    want = model["mesh_stiffness_harmonic"].values[0]
    assert np.abs(k - want).max() < 1e-12 * want[0].real
    assert model["mesh_row_contact_load"].values[rows].sum() == pytest.approx(
        float(model["normal_load"][0]), rel=1e-9)
    k_bar, gap = model["mesh_row_stiffness"].values[rows], model["mesh_row_gap"].values[rows]
    assert abs(k_bar @ gap) < 1e-9 * k_bar.sum() * np.abs(gap).max() + 1e-6
    aligned = float(model["mesh_load_centroid"][0])
    for fma, sign in ((20e-6, -1), (-20e-6, 1)):
        _, _, tilted, _ = run(helical(misalignment=fma), speeds=(3000.0,))
        shift = float(tilted["mesh_load_centroid"][0]) - aligned
        assert sign * shift > 1e-3, (fma, shift)


def test_moving_load_centroid_excites_the_bearings(runs):
    """Kind: comparison with the point element (the issue's missing physics). With
    ε_β ≈ 0.98 the mesh stiffness hardly fluctuates, so uniform shares of its lines leave
    the bearings almost unexcited at fe1 (observed 1.1 N at most); the rows from the tooth
    contact carry the contact lines' sweep across the face, a moment of W × (centroid
    swing) about the tilt axis, which loads the input bearings B1/B2 by hundreds of newtons
    (observed 514 N, 414 N). Asserted: the largest fe1 force over the bearings is at least
    50 times that of the uniform shares, and above 100 N."""
    level = {}
    for key in ("face", "uniform"):
        _, _, _, ds = runs[key]
        idx = int(np.flatnonzero(np.all(ds["mesh_order"].values == [1, 0], axis=1)
                                 & np.all(ds["shaft_order"].values == 0, axis=1))[0])
        level[key] = np.abs(ds["bearing_load"].values[0, :, :3, idx]).max()
    assert level["face"] > 100.0
    assert level["face"] > 50.0 * level["uniform"]


def test_mirror_study_with_face_rows(runs):
    """Kind: invariant (tests/test_mirror.py with the face rows on): the mirrored helical
    study (hands swapped, input reversed, Y → −Y) keeps the helix sense and gives the
    mirrored bearing loads at every line to 1e-9 of the largest (observed 5e-13)."""
    a = runs["face"][3]["bearing_load"].values[0]
    b = runs["mirror"][3]["bearing_load"].values[0]
    assert np.abs(a * MIRROR[None, :, None] - b).max() < 1e-9 * np.abs(a).max()
