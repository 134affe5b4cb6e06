"""Property: the study loader refuses a damaged study only with a ``ConfigError`` naming a key
of it (issue #15 item 2). A mutated copy of the default study (one key deleted or renamed, one
value replaced by another type, scaled by 1e-3, 1e3, -1 or 0, made NaN or infinite, or emptied)
either passes :func:`pipeline.study.cases.prepare_study` (and then every case's drive train
builds, or is refused with a ``ConfigError``) or raises a ``ConfigError`` whose key path exists
in the mutated study (or its parent does: a deleted key); never another exception.

Kind: property-based (hypothesis, derandomized: the same examples on every run); the outcome
is exact (the exception's type and the existence of its key path)."""

from __future__ import annotations

import copy
import math
import re
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pipeline.config.errors import ConfigError
from pipeline.config.load import DEFAULT_CONFIG_PATH
from pipeline.study.cases import prepare_study
from pipeline.study.train import build_drive_train
from pipeline.study.train_spec import train_spec

from support import default_config

SETTINGS = settings(max_examples=60, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow])

#: replacements of another type than the value's
OTHER_TYPES: tuple[Any, ...] = ("text", 7, 2.5, True, None, [1.0], {"x": 1})
MUTATIONS = ("delete", "rename", "type", "scale", "nan", "inf", "empty")
SCALES = (1e-3, 1e3, -1.0, 0.0)


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    """Every key path (dict keys and list indices) of ``node``, parents first."""
    out = []
    items = node.items() if isinstance(node, dict) else (
        enumerate(node) if isinstance(node, list) else ())
    for key, value in items:
        out.append((*prefix, key))
        out += _paths(value, (*prefix, key))
    return out


PATHS = _paths(default_config())


def mutate(study: dict, path: tuple, kind: str, data) -> dict | None:
    """A copy of ``study`` with the entry at ``path`` mutated (None: ``kind`` does not apply,
    e.g. a number scaled where the value is text)."""
    out = copy.deepcopy(study)
    parent = out
    for key in path[:-1]:
        parent = parent[key]
    key, value = path[-1], parent[path[-1]]
    number = isinstance(value, int | float) and not isinstance(value, bool)
    if kind == "delete":
        del parent[key]
    elif kind == "rename":
        if not isinstance(parent, dict):
            return None
        parent[f"{key}_renamed"] = parent.pop(key)
    elif kind == "type":
        choices = [v for v in OTHER_TYPES if type(v) is not type(value)]
        parent[key] = copy.deepcopy(data.draw(st.sampled_from(choices), label="replacement"))
    elif kind == "scale":
        if not number:
            return None
        parent[key] = value * data.draw(st.sampled_from(SCALES), label="factor")
    elif kind in ("nan", "inf"):
        if not number:
            return None
        parent[key] = math.nan if kind == "nan" else -math.inf if value < 0 else math.inf
    elif kind == "empty":
        if not isinstance(value, list | dict):
            return None
        parent[key] = type(value)()
    return out


def _tokens(text: str) -> list:
    return [int(t[1:-1]) if t.startswith("[") else t
            for t in re.findall(r"\[\d+\]|[^.\[\]]+", text)]


def _depth(node: Any, parts: list) -> int:
    """How many leading parts of the key path ``parts`` exist in ``node``."""
    for depth, part in enumerate(parts):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
        else:
            return depth
    return len(parts)


def names_a_key(error: ConfigError, study: dict) -> bool:
    """The error's key path exists in ``study`` (or in its case's override), or its parent
    does."""
    if error.path == "<root>":
        return True
    parts = _tokens(error.path)
    roots = [study]
    cases = study.get("cases")
    if error.case and isinstance(cases, dict) and isinstance(cases.get(error.case), dict):
        roots.append(cases[error.case])
    return any(_depth(root, parts) >= len(parts) - 1 for root in roots)


def check_built(study_obj) -> None:
    """Every case's drive train builds (unit mean mesh stiffnesses: the model stage's first
    step) or is refused with a ConfigError."""
    for name, case in study_obj.cases.items():
        spec = train_spec(case.config, name)
        build_drive_train(spec, {mesh.name: 8e8 for mesh in spec.meshes})


@SETTINGS
@given(data=st.data())
def test_mutated_study_passes_or_names_a_key(data):
    study = default_config()
    path = data.draw(st.sampled_from(PATHS), label="key")
    kind = data.draw(st.sampled_from(MUTATIONS), label="mutation")
    mutated = mutate(study, path, kind, data)
    if mutated is None:
        return
    try:
        check_built(prepare_study(mutated, DEFAULT_CONFIG_PATH.parent))
    except ConfigError as error:
        assert names_a_key(error, mutated), f"{error} (path {error.path!r})"


def test_key_path_reading_sees_lists_and_deleted_keys():
    """Kind: closed form (the helper the property relies on)."""
    study = {"report": {"cases": ["a", "b"]}, "gears": {"p": {"teeth": 3}}}
    assert names_a_key(ConfigError("report.cases[1]", "b", "x"), study)
    assert names_a_key(ConfigError("gears.p.module", None, "missing"), study)
    assert not names_a_key(ConfigError("gears.q.module", None, "x"), study)
    assert not names_a_key(ConfigError("report.cases[5].x", None, "x"), study)


@pytest.mark.parametrize("path, value", [
    (("meshes", "spur", "excitation", "mean_stiffness"), math.nan),
    (("bearings", "B3", "stiffness", "radial"), math.inf),
    (("shafts", "input", "axis", 2), math.nan),
    (("shafts", "output", "max_element_length"), math.nan),
    (("gears", "spur_wheel", "bore_diameter"), math.nan),
])
def test_nan_and_inf_are_refused_by_key(path, value):
    """Kind: regression of the crashes the property found (ValueError from numpy, the FE
    mesh, the gear geometry: YAML ``.nan`` and ``.inf`` pass the schema's number type and
    bounds). The loader names the key."""
    study = default_config()
    parent = study
    for key in path[:-1]:
        parent = parent[key]
    parent[path[-1]] = value
    with pytest.raises(ConfigError, match="must be a finite number") as info:
        prepare_study(study, DEFAULT_CONFIG_PATH.parent)
    assert _tokens(info.value.path) == list(path)


@pytest.mark.parametrize("value", [7, "text", [1.0]])
def test_case_meshes_of_another_type_are_refused_by_key(value):
    """Kind: regression of a crash the property found (AttributeError in
    ``config.load.merge_case``: a case's ``meshes`` that is not a mapping)."""
    study = default_config()
    study["cases"]["realistic"]["meshes"] = value
    with pytest.raises(ConfigError, match="must be of type object") as info:
        prepare_study(study, DEFAULT_CONFIG_PATH.parent)
    assert (info.value.path, info.value.case) == ("meshes", "realistic")
    assert names_a_key(info.value, study)
