"""Semantic checks of pipeline.study.checks: the value a message says would fit is accepted,
the warnings of what runs but is probably not meant, and the closed forms behind the messages.

Kinds of check: second method (the fix a message proposes, applied to the study, removes the
error: the message and the checks agree), closed form (the undercut limit of the generating
rack against the rack generation of pipeline.gears.profile, exact at the integer tooth
count), invariant (the default study gives no warning; a held model has no free direction).
"""

from __future__ import annotations

import math
import re

import pytest

from pipeline.config.errors import ConfigError
from pipeline.gears.profile import tooth_profile
from pipeline.study.cases import prepare_study
from pipeline.study.checks import did_you_mean, free_directions

from support import default_config

_FIX = re.compile(r"set (gears\.\w+\.\w+)(?: ≥| ≤|:) (-?\d[\d.]*(?:e[+-]?\d+)?)")


def _error(cfg, tmp_path) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        prepare_study(cfg, tmp_path)
    return info.value


def _set(cfg, dotted: str, value) -> None:
    *head, last = dotted.split(".")
    node = cfg
    for key in head:
        node = node[key]
    node[last] = value


def _accepted_or_elsewhere(cfg, tmp_path, path: str) -> None:
    """The study passes, or fails on another key than the one fixed."""
    try:
        prepare_study(cfg, tmp_path)
    except ConfigError as exc:
        assert exc.path != path, str(exc)


@pytest.mark.parametrize("change", [
    {"gears.spur_pinion.addendum_coefficient": 0.4,
     "gears.spur_wheel.addendum_coefficient": 0.4},
    {"gears.spur_wheel.addendum_coefficient": 1.3},
    {"gears.spur_pinion.teeth": 9, "gears.spur_pinion.bore_diameter": 0.01,
     "gears.spur_wheel.teeth": 87},
    {"gears.spur_pinion.teeth": 9, "gears.spur_pinion.profile_shift": 0.6,
     "gears.spur_pinion.bore_diameter": 0.01, "gears.spur_wheel.teeth": 87,
     "gears.spur_wheel.profile_shift": -0.6, "gears.spur_wheel.addendum_coefficient": 1.2,
     "gears.spur_wheel.dedendum_coefficient": 1.6},
    {"gears.spur_pinion.module": 0.004},
    {"gears.spur_wheel.module": 0.003},
], ids=["contact-ratio", "clearance", "undercut", "interference", "module-pinion",
        "module-wheel"])
def test_the_gear_value_a_message_proposes_is_accepted(tmp_path, change):
    """Second method: the value after 'set gears.<g>.<key>' removes the error on that key
    (for the undercut, the shift is given to the pinion and taken from the wheel, as the
    message says, so that the centre distance stays)."""
    cfg = default_config()
    for dotted, value in change.items():
        _set(cfg, dotted, value)
    error = _error(cfg, tmp_path)
    found = _FIX.search(error.reason)
    assert found, error.reason
    key, value = found.group(1), float(found.group(2))
    assert key == error.path, str(error)
    _set(cfg, key, value)
    if key.endswith("profile_shift"):
        _set(cfg, "gears.spur_wheel.profile_shift",
             cfg["gears"]["spur_wheel"].get("profile_shift", 0.0) - value
             + change.get("gears.spur_pinion.profile_shift", 0.0))
    _accepted_or_elsewhere(cfg, tmp_path, key)


def test_the_shaft_origin_a_message_proposes_is_accepted(tmp_path):
    """Second method: moving the blamed shaft origin where the message says restores the
    centre distance (the default study again)."""
    cfg = default_config()
    cfg["shafts"]["intermediate"]["origin"][1] += 0.002
    error = _error(cfg, tmp_path)
    assert error.path == "shafts.intermediate.origin"
    moved = re.search(r"move shafts\.intermediate\.origin to \[([^\]]+)\]", error.reason)
    cfg["shafts"]["intermediate"]["origin"] = [float(v) for v in moved.group(1).split(",")]
    _accepted_or_elsewhere(cfg, tmp_path, error.path)


@pytest.mark.parametrize("x", [0.0, 0.3, -0.2])
def test_undercut_limit_matches_the_rack_generation(x):
    """Closed form: z_min = 2 (h_fP* − ρ_fP* (1 − sin α) − x) / sin²α (spur) is the smallest
    tooth count the rack of pipeline.gears.profile does not undercut (exact at integers)."""
    from pipeline.study.checks import _rack_undercut_limits

    class Spec:  # the fields _rack_undercut_limits reads
        normal_pressure_angle = math.radians(20.0)
        helix_angle = 0.0
        dedendum_coefficient = (1.25, 1.25)
        tip_radius_coefficient = (0.25, 0.25)
        teeth = (20, 40)
        profile_shift = (x, 0.0)

    _, z_min = _rack_undercut_limits(Spec, 0)
    profile = lambda z: tooth_profile(z, 0.004, Spec.normal_pressure_angle, 0.0, x,  # noqa: E731
                                      1.0, 1.25, 0.25)
    assert not profile(z_min).undercut
    assert profile(z_min - 1).undercut


def test_default_study_gives_no_warning(tmp_path):
    """Invariant: the default study runs without a ConfigWarning (the warnings themselves are
    entries of the corpus, tests/bad_inputs, with ``warning: true``)."""
    assert prepare_study(default_config(), tmp_path).warnings == ()


def test_a_held_model_has_no_free_direction():
    """Invariant: the null space of the default model is the train's spin alone."""
    from pipeline.config.load import load_schema, validate_schema
    from pipeline.fem import assembly, static
    from pipeline.study.train import build_drive_train
    from pipeline.study.train_spec import train_spec

    cfg = validate_schema(default_config(), load_schema())
    cfg.pop("cases")
    built = build_drive_train(train_spec(cfg), {"spur": 8e8, "bevel": 7e8})
    basis = static.null_space(assembly.stiffness_matrix(built.model))
    assert basis.shape[1] == 1
    assert free_directions(basis, built.model) == {}


def test_did_you_mean():
    assert did_you_mean("spur_wheal", ["spur_pinion", "spur_wheel"]) == \
        " (did you mean 'spur_wheel'?)"
    assert did_you_mean("zzz", ["input", "output"]) == ""
