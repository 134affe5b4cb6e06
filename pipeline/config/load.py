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
import re
from collections import deque
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import jsonschema

from pipeline.config.errors import ConfigError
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
    for name, mesh in (override.get("meshes") or {}).items():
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
    where the schema asks for one.

    Returns
    -------
    dict
        ``cfg`` itself, completed with the schema defaults.

    Raises
    ------
    ConfigError
        The first (most specific) schema violation, with its key path.
    """
    schema = load_schema() if schema is None else schema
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
            # absolute: best_match may pick an error of a oneOf branch, whose path is relative
            raise ConfigError(_path_text(error.absolute_path), error.instance,
                              _schema_reason(error), case)
    raise ConfigError("<root>", None, "schema validation did not settle", case)


def _most_relevant(errors: list):
    best = jsonschema.exceptions.best_match(errors)
    return best if best is not None else errors[0]


def _schema_reason(error) -> str:
    validator = error.validator
    if validator == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        given = error.instance if isinstance(error.instance, dict) else {}
        extra = sorted(set(given) - set(allowed))
        return f"unknown key(s) {extra}; allowed keys are {allowed}"
    if validator == "required":
        return error.message.replace("'", "`") + " (required key missing)"
    if validator == "enum":
        return f"must be one of {error.validator_value}"
    if validator in ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"):
        sign = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=", "exclusiveMaximum": "<"}
        return f"must be {sign[validator]} {error.validator_value}"
    if validator == "pattern":
        return "must be a name: a letter, then letters, digits, '_' or '-'"
    if validator == "type":
        return f"must be of type {error.validator_value}"
    return error.message


# --------------------------------------------------------------------------------------------
# The study and its cases
# --------------------------------------------------------------------------------------------


def resolve_path(name: str | Path, base_dir: str | Path) -> Path:
    """A file name of the study, resolved against the study's folder when relative."""
    path = Path(name)
    return path if path.is_absolute() else (Path(base_dir) / path).resolve()

