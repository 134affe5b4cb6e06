"""Loading a study: YAML files, case merging, JSON-schema validation with defaults.

A study is a YAML mapping whose keys are documented in ``config/README.md`` and typed in
``config/schema.yaml``. This module reads it, merges cases onto the base study (mappings
merge, lists and scalars replace) and validates each against the schema, filling in the
schema's defaults: after :func:`validate_schema` every defaulted key is present, so no code
downstream restates a default. The semantic checks and the typed specs are the study layer's
(:mod:`pipeline.study`).
"""

from __future__ import annotations

import copy
import math
import re
from collections import deque
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import jsonschema

from pipeline.config.errors import ConfigError, nearest
from pipeline.config.units import MISTAKES, number, unit_hint, unit_words, with_unit
from pipeline.config.yaml_text import read_study_yaml

#: The JSON schema of a study (YAML form), beside the default study.
SCHEMA_PATH = Path(__file__).resolve().parents[2] / "config" / "schema.yaml"
#: The default study.
DEFAULT_CONFIG_PATH = Path(__file__).resolve().parents[2] / "config" / "config.yaml"

#: Name of the single case of a study without ``cases``.
BASE_CASE = "base"

_NUMBER_RE = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$")


# --------------------------------------------------------------------------------------------
# Loading, merging, canonical form
# --------------------------------------------------------------------------------------------


def load_yaml(path: str | Path) -> dict:
    """Read a YAML study file into a dict, strictly (:func:`~pipeline.config.yaml_text.
    read_study_yaml`: a duplicate key, a tab in an indentation, a plain ``yes``/``no``/``on``/
    ``off``, a syntax error, an empty or non-UTF-8 file are each a :class:`ConfigError` naming
    the file and line)."""
    return read_study_yaml(path)


def deep_merge(base: Mapping, override: Mapping) -> dict:
    """Merge ``override`` onto ``base``: mappings merge recursively, anything else replaces.

    Neither argument is modified.
    """
    merged = copy.deepcopy(dict(base))
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = deep_merge(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def merge_case(base: Mapping, override: Mapping) -> dict:
    """Merge a case onto the base study.

    A deep merge (:func:`deep_merge`), except that a mesh ``excitation`` whose ``method``
    differs from the base's replaces the base's excitation whole (keys of another method do
    not carry over).
    """
    merged = deep_merge(base, override)
    meshes = override.get("meshes")   # not a mapping: the merged case's schema refuses it
    for name, mesh in (meshes.items() if isinstance(meshes, Mapping) else ()):
        excitation = (mesh or {}).get("excitation") if isinstance(mesh, Mapping) else None
        base_mesh = (base.get("meshes") or {}).get(name) or {}
        base_method = (base_mesh.get("excitation") or {}).get("method")
        if isinstance(excitation, Mapping) and excitation.get("method", base_method) != base_method:
            merged["meshes"][name]["excitation"] = copy.deepcopy(dict(excitation))
    return merged



def load_schema(path: str | Path = SCHEMA_PATH) -> dict:
    """The study JSON schema (stored as YAML)."""
    return load_yaml(path)


def _path_text(parts: deque | list) -> str:
    text = ""
    for part in parts:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text or "<root>"


def _set_in(cfg: dict, parts: list, value: Any) -> None:
    target = cfg
    for part in parts[:-1]:
        target = target[part]
    target[parts[-1]] = value


def _defaulting_validator(schema: dict):
    """A Draft 2020-12 validator that fills in ``default`` values of object properties."""
    base = jsonschema.Draft202012Validator
    validate_properties = base.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema_):
        if isinstance(instance, dict):
            for name, subschema in properties.items():
                if isinstance(subschema, dict) and "default" in subschema and name not in instance:
                    instance[name] = copy.deepcopy(subschema["default"])
        yield from validate_properties(validator, properties, instance, schema_)

    cls = jsonschema.validators.extend(base, {"properties": set_defaults})
    return cls(schema)


def validate_schema(cfg: dict, schema: dict | None = None, case: str | None = None) -> dict:
    """Validate a study (or one merged case) against the schema; fill defaults in place.

    Numbers that YAML 1.1 reads as strings (``1e8`` without a dot) are converted to numbers
    where the schema asks for one. A NaN or infinite number (YAML ``.nan``, ``.inf``), which
    JSON-schema bounds let through (every comparison with NaN is false), is refused first.

    Returns
    -------
    dict
        ``cfg`` itself, completed with the schema defaults.

    Raises
    ------
    ConfigError
        The first (most specific) schema violation, with its key path; an unknown key names the
        nearest allowed keys, a bound its unit (``x-unit`` of the schema) and, when the value
        looks like another unit, the value that would fit (:func:`pipeline.config.units.unit_hint`).
    """
    schema = load_schema() if schema is None else schema
    _check_finite(cfg, [], case)
    validator = _defaulting_validator(schema)
    for _ in range(1000):  # each pass converts at least one numeric string
        errors = sorted(validator.iter_errors(cfg), key=lambda e: (len(e.path), list(e.path)))
        if not errors:
            return cfg
        converted = False
        for error in errors:
            expected = error.validator_value if error.validator == "type" else None
            wants_number = expected in ("number", "integer") or (
                isinstance(expected, list) and "number" in expected
            )
            if wants_number and isinstance(error.instance, str) and _NUMBER_RE.match(
                error.instance.strip()
            ):
                number = float(error.instance)
                if expected == "integer" and number.is_integer():
                    number = int(number)
                _set_in(cfg, list(error.path), number)
                converted = True
        if not converted:
            error = _most_relevant(errors)
            path = list(error.absolute_path)  # absolute: best_match may pick a oneOf branch's
            value = error.instance
            if error.validator == "additionalProperties":
                extra = _unknown_keys(error)
                if extra:  # the unknown key itself is what the user got wrong
                    path, value = [*path, extra[0]], error.instance[extra[0]]
            reason = _schema_reason(error, schema)
            if error.validator == "required":
                reason += _new_entry_hint(cfg, schema, path)
            raise ConfigError(_path_text(path), value, reason, case)
    raise ConfigError("<root>", None, "schema validation did not settle", case)


def _new_entry_hint(cfg: dict, schema: dict, path: list) -> str:
    """For an entry of a name map (gears, meshes, bearings, ...) missing a required key: when
    its name is close to another entry's, most likely a case meant to override that entry and
    misspelt its name (``"; 'spurr' is a new mesh entry: did you mean 'spur'?"``)."""
    if not path or not isinstance(path[-1], str):
        return ""
    parent = cfg
    for part in path[:-1]:
        parent = parent[part]
    extra = schema_node(schema, path[:-1])[0].get("additionalProperties")
    if not (isinstance(parent, Mapping) and isinstance(extra, dict) and extra):
        return ""
    hint = nearest(path[-1], [k for k in parent if k != path[-1]])
    return f"; '{path[-1]}' is a new entry of {_path_text(path[:-1])}: {hint}" if hint else ""


def _check_finite(node: Any, path: list, case: str | None) -> None:
    """Refuse a NaN or an infinite number anywhere in the study (YAML ``.nan``, ``.inf``)."""
    if isinstance(node, float) and not math.isfinite(node):
        raise ConfigError(_path_text(path), node,
                          "must be a finite number (YAML .nan and .inf are not values of a study)",
                          case)
    if isinstance(node, Mapping):
        for key, value in node.items():
            _check_finite(value, [*path, key], case)
    elif isinstance(node, list):
        for index, value in enumerate(node):
            _check_finite(value, [*path, index], case)


def _most_relevant(errors: list):
    """The error to report: an unknown key first (a misspelt key also makes the key it meant
    missing: the unknown key is the cause), else jsonschema's best match."""
    unknown = [e for e in errors if e.validator == "additionalProperties" and _unknown_keys(e)]
    if unknown:
        return min(unknown, key=lambda e: len(e.absolute_path))
    best = jsonschema.exceptions.best_match(errors)
    return best if best is not None else errors[0]


def _unknown_keys(error) -> list[str]:
    allowed = set(error.schema.get("properties", {}))
    given = error.instance if isinstance(error.instance, dict) else {}
    return sorted(str(k) for k in set(given) - allowed)


def schema_node(schema: dict, parts: list) -> tuple[dict, str | None]:
    """The schema of the key at ``parts`` (``$ref`` resolved, its sibling keys kept) and its
    unit (``x-unit``; an item of a list has the unit of its list). ``({}, None)`` when the
    schema does not describe the key."""
    defs = schema.get("$defs", {})
    node, unit = _resolved(schema, defs), None
    for part in parts:
        unit = node.get("x-unit", unit) if isinstance(part, int) else None
        branches = node.get("oneOf", [node])
        child = None
        for branch in (_resolved(b, defs) for b in branches):
            if isinstance(part, int) and isinstance(branch.get("items"), dict):
                child = branch["items"]
            elif not isinstance(part, int) and part in branch.get("properties", {}):
                child = branch["properties"][part]
            elif not isinstance(part, int) and isinstance(branch.get("additionalProperties"),
                                                          dict):
                child = branch["additionalProperties"]
            if child is not None:
                break
        if child is None:
            return {}, None
        node = _resolved(child, defs)
    return node, node.get("x-unit", unit)


def unit_of(schema: dict, parts: list) -> str | None:
    """The unit of the key at ``parts``; of the two units of a bearing or coupling term
    (``N/m or N·s/m``) the stiffness's or the damping's, by the path."""
    unit = schema_node(schema, parts)[1]
    if unit and " or " in unit:
        stiffness, damping = unit.split(" or ", 1)
        unit = damping if "damping" in parts else stiffness
    return unit


def _resolved(node: dict, defs: dict) -> dict:
    while isinstance(node, dict) and "$ref" in node:
        target = defs[node["$ref"].rsplit("/", 1)[-1]]
        node = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
    return node


_SIGNS = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=", "exclusiveMaximum": "<"}
_UNIT_TEXT_RE = re.compile(r"^\s*([+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)\s*(\S.*?)\s*$")


def _within(node: dict, value: float) -> bool:
    """Whether ``value`` satisfies the numeric bounds of the schema ``node``."""
    tests = {"minimum": value >= node.get("minimum", value),
             "exclusiveMinimum": "exclusiveMinimum" not in node or value > node["exclusiveMinimum"],
             "maximum": value <= node.get("maximum", value),
             "exclusiveMaximum": "exclusiveMaximum" not in node or value < node["exclusiveMaximum"]}
    return all(tests.values())


def _schema_reason(error, schema: dict | None = None) -> str:
    validator = error.validator
    parts = list(error.absolute_path)
    unit = unit_of(schema, parts) if schema is not None else None
    if validator == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        extra = _unknown_keys(error)
        hints = [(key, nearest(key, allowed)) for key in extra]
        if len(extra) == 1:
            hint = f" — {hints[0][1]}" if hints[0][1] else ""
            return f"unknown key '{extra[0]}'{hint} (allowed keys: {', '.join(allowed)})"
        said = "; ".join(f"'{key}': {hint}" for key, hint in hints if hint)
        return (f"unknown keys {extra}{f' — {said}' if said else ''} "
                f"(allowed keys: {', '.join(allowed)})")
    if validator == "required":
        return error.message.replace("'", "`") + " (required key missing)"
    if validator == "enum":
        hint = nearest(error.instance, [str(v) for v in error.validator_value]) if isinstance(
            error.instance, str) else ""
        return f"{hint + ' ' if hint else ''}must be one of {error.validator_value}"
    if validator in _SIGNS:
        text = f"must be {_SIGNS[validator]} {with_unit(error.validator_value, unit)}"
        hint = unit_hint(error.instance, unit, lambda v: _within(error.schema, v))
        return f"{text} ({unit_words(unit)}: {hint})" if hint else text
    if validator == "pattern":
        return "must be a name: a letter, then letters, digits, '_' or '-'"
    if validator == "type":
        return _type_reason(error, unit)
    return error.message


def _type_reason(error, unit: str | None) -> str:
    """``must be of type number``; a number written with a unit (``"40 mm"``) gets the bare
    number in the unit asked."""
    text = f"must be of type {error.validator_value}"
    wants_number = error.validator_value in ("number", "integer")
    match = _UNIT_TEXT_RE.match(error.instance) if isinstance(error.instance, str) else None
    if not (wants_number and unit and match):
        return f"{text} (in {unit})" if wants_number and unit and unit != "1" else text
    given, written = float(match.group(1)), match.group(2)
    if written.replace(" ", "") == unit.replace(" ", ""):
        return f"{text}: write {given:.4g} without the unit (the unit is {unit})"
    for mistake in MISTAKES.get(unit, ()):
        if written.replace(" ", "") == mistake.unit.replace(" ", ""):
            converted = number(given * mistake.factor)
            return (f"{text} in {unit}: {given:.4g} {written} is {converted} {unit}; "
                    f"write {converted}")
    return f"{text} in {unit}, without a unit"


# --------------------------------------------------------------------------------------------
# The study and its cases
# --------------------------------------------------------------------------------------------


def resolve_path(name: str | Path, base_dir: str | Path) -> Path:
    """A file name of the study, resolved against the study's folder when relative."""
    path = Path(name)
    return path if path.is_absolute() else (Path(base_dir) / path).resolve()

