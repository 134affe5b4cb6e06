"""Study configuration: loading, schema validation, cases, semantic checks and config slices.

This module is the configuration boundary of the package. A study is a YAML mapping whose keys
are documented in ``config/README.md`` and typed in ``config/schema.yaml``. Here it is

1. validated against the JSON schema, defaults filled in (:func:`validate_schema`);
2. split into cases: each entry of ``cases`` is deep-merged onto the base study (mappings
   merge, lists and scalars replace); a study without ``cases`` has one case, ``base``;
3. checked for what a schema cannot express (:func:`check_case`): names that resolve, stations
   on their shaft, meshing gears with compatible modules and a centre distance consistent with
   their shaft positions and axes, tables that cover the torques, and so on;
4. cut into the *slices* each stage reads (:func:`ste_slice`, ...), serialised as canonical
   JSON so that Snakemake reruns exactly the jobs whose inputs changed.

Every error is a :class:`ConfigError` naming the key path, the value and the reason, raised
before any job runs.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import re
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
import yaml

from pipeline.canonical import (  # noqa: F401 (canonical_json, config_hash re-exported)
    canonical_json,
    config_hash,
    number_label,
)
from pipeline.gears import geometry
from pipeline.gears.errors import GearGeometryError, ModificationError

#: The JSON schema of a study (YAML form), beside the default study.
SCHEMA_PATH = Path(__file__).resolve().parents[1] / "config" / "schema.yaml"
#: The default study.
DEFAULT_CONFIG_PATH = Path(__file__).resolve().parents[1] / "config" / "config.yaml"

#: Name of the single case of a study without ``cases``.
BASE_CASE = "base"

_NUMBER_RE = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$")


class ConfigError(ValueError):
    """A study configuration that cannot be run.

    Parameters
    ----------
    path : str
        Dotted key path of the offending entry, for example ``meshes.spur.driver``.
    value : Any
        The offending value.
    reason : str
        Why it is refused.
    case : str, optional
        Name of the case whose merged configuration failed.
    """

    def __init__(self, path: str, value: Any, reason: str, case: str | None = None):
        self.path = path
        self.value = value
        self.reason = reason
        self.case = case
        where = f" (case '{case}')" if case else ""
        shown = _short_repr(value)
        super().__init__(f"config key '{path}'{where} = {shown}: {reason}")


def _short_repr(value: Any, limit: int = 120) -> str:
    text = json.dumps(value, sort_keys=True, default=str) if not isinstance(value, str) else repr(
        value
    )
    return text if len(text) <= limit else text[: limit - 3] + "..."


# --------------------------------------------------------------------------------------------
# Loading, merging, canonical form
# --------------------------------------------------------------------------------------------


def load_yaml(path: str | Path) -> dict:
    """Read a YAML study file into a dict (an empty file gives ``{}``)."""
    with open(path, encoding="utf-8") as handle:
        data = yaml.safe_load(handle)
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError("<root>", type(data).__name__,
                          f"the study file {path} must hold a mapping")
    return data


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


def format_torque(torque: float) -> str:
    """Label of an input torque in result paths: ``955.0 → '955'``, ``512.5 → '512.5'``
    (:func:`pipeline.canonical.number_label`)."""
    return number_label(torque)


# --------------------------------------------------------------------------------------------
# Schema validation
# --------------------------------------------------------------------------------------------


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
            raise ConfigError(_path_text(error.path), error.instance, _schema_reason(error), case)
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


@dataclass(frozen=True)
class SpeedBlock:
    """One block of input-shaft speeds (the unit of recomputation of the response stage).

    Attributes
    ----------
    name : str
    speeds_rpm : tuple of float, rpm
    """

    name: str
    speeds_rpm: tuple[float, ...]


@dataclass(frozen=True)
class Case:
    """One case of a study: its merged, validated and checked configuration.

    Attributes
    ----------
    name : str
    config : dict
        The merged configuration (schema defaults filled in; user units: deg, rpm).
    base_dir : Path
        Folder against which relative file names of the study are resolved.
    """

    name: str
    config: dict
    base_dir: Path

    @property
    def meshes(self) -> list[str]:
        return list(self.config["meshes"])

    @property
    def torques(self) -> list[float]:
        return [float(t) for t in self.config["operating"]["torques"]]

    @property
    def torque_labels(self) -> list[str]:
        return [format_torque(t) for t in self.torques]

    @property
    def speed_blocks(self) -> list[SpeedBlock]:
        return [speed_block(b) for b in self.config["operating"]["speeds_rpm"]]

    def torque(self, label: str) -> float:
        """The input torque [N·m] whose result-path label is ``label``."""
        for value in self.torques:
            if format_torque(value) == label:
                return value
        raise KeyError(f"case '{self.name}' has no torque labelled {label!r}")


@dataclass(frozen=True)
class Study:
    """A validated study: its cases by name (one case ``base`` without ``cases``)."""

    cases: dict[str, Case] = field(default_factory=dict)
    base_dir: Path = Path(".")

    def case(self, name: str) -> Case:
        return self.cases[name]


def speed_block(block: Mapping) -> SpeedBlock:
    """Speeds [rpm] of one entry of ``operating.speeds_rpm``."""
    if "values" in block:
        speeds = tuple(float(v) for v in block["values"])
    else:
        speeds = tuple(float(v) for v in np.linspace(block["start"], block["stop"], block["num"]))
    return SpeedBlock(name=block["name"], speeds_rpm=speeds)


def prepare_study(
    raw: Mapping, base_dir: str | Path = ".", schema: dict | None = None, check: bool = True
) -> Study:
    """Validate a raw study mapping and build its cases.

    Parameters
    ----------
    raw : mapping
        The study as read from YAML (it is not modified).
    base_dir : path
        Folder of the study file: relative file names (STE tables) are resolved against it.
    schema : dict, optional
        The JSON schema (default: ``config/schema.yaml``).
    check : bool
        Run the semantic checks of :func:`check_case` (default True).

    Raises
    ------
    ConfigError
        On the first problem found, before anything is computed.
    """
    schema = load_schema() if schema is None else schema
    base = validate_schema(copy.deepcopy(dict(raw)), schema)
    base_dir = Path(base_dir).resolve()
    overrides = base.pop("cases", {}) or {}
    cases: dict[str, Case] = {}
    if not overrides:
        overrides = {BASE_CASE: {}}
    for name, override in overrides.items():
        if "cases" in override:
            raise ConfigError(f"cases.{name}.cases", override["cases"], "cases cannot be nested")
        merged = merge_case(base, override)
        merged = validate_schema(merged, schema, case=name)
        merged.pop("cases", None)
        if check:
            check_case(merged, base_dir, case=name)
        cases[name] = Case(name=name, config=merged, base_dir=base_dir)
    return Study(cases=cases, base_dir=base_dir)


# --------------------------------------------------------------------------------------------
# Semantic checks
# --------------------------------------------------------------------------------------------


def shaft_length(shaft: Mapping) -> float:
    """Total length [m] of a shaft from its sections."""
    return float(sum(section["length"] for section in shaft["sections"]))


def unit_vector(vector, path: str, case: str | None = None) -> np.ndarray:
    """Normalised copy of a 3-vector; a zero vector is a :class:`ConfigError`."""
    vec = np.asarray(vector, dtype=float)
    norm = float(np.linalg.norm(vec))
    if norm < 1e-12:
        raise ConfigError(path, list(vector), "a direction must not be the zero vector", case)
    return vec / norm


def station_position(cfg: Mapping, shaft_name: str, station: float) -> np.ndarray:
    """Housing-frame position [m] of a station of a shaft."""
    shaft = cfg["shafts"][shaft_name]
    return np.asarray(shaft["origin"], float) + station * unit_vector(shaft["axis"], "axis")


def _check_ref(cfg, kind: str, name: Any, path: str, case: str | None) -> None:
    if name not in cfg.get(kind, {}):
        known = sorted(cfg.get(kind, {}))
        raise ConfigError(path, name, f"no {kind[:-1]} of that name; known {kind}: {known}", case)


def _check_station(cfg, shaft: str, station: float, path: str, case: str | None) -> None:
    length = shaft_length(cfg["shafts"][shaft])
    if not 0.0 <= station <= length + 1e-12:
        raise ConfigError(
            path, station,
            f"station is off shaft '{shaft}' (length {length:g} m, stations 0 to it)", case,
        )


def check_damping(cfg: Mapping, case: str | None = None) -> None:
    """Refuse damping that would act on the inertial ground (``damping.rayleigh_mass`` > 0):
    α M is a force on the train that no bearing carries, so the bearing loads would not
    balance the inertia of the train (see :mod:`pipeline.damping`)."""
    alpha = cfg.get("damping", {}).get("rayleigh_mass", 0.0)
    if alpha:
        raise ConfigError(
            "damping.rayleigh_mass", alpha,
            "mass-proportional damping alpha*M acts on the inertial ground: a force on the "
            "train that no bearing carries, so the bearing loads would not balance the inertia "
            "of the train; leave it at 0 and use damping.modal_ratio (fitted as internal "
            "damping), damping.rayleigh_stiffness, or bearing and mesh damping", case)


def check_case(cfg: Mapping, base_dir: str | Path = ".", case: str | None = None) -> None:
    """Semantic checks of one merged case (what the schema cannot express).

    Raises
    ------
    ConfigError
        On the first problem found.
    """
    for name, shaft in cfg["shafts"].items():
        _check_ref(cfg, "materials", shaft["material"], f"shafts.{name}.material", case)
        unit_vector(shaft["axis"], f"shafts.{name}.axis", case)
        for i, section in enumerate(shaft["sections"]):
            if section.get("inner_diameter", 0.0) >= section["outer_diameter"]:
                raise ConfigError(
                    f"shafts.{name}.sections[{i}].inner_diameter", section["inner_diameter"],
                    f"must be smaller than outer_diameter ({section['outer_diameter']} m)", case,
                )
    located = [("disks", cfg.get("disks", {})), ("gears", cfg["gears"]),
               ("bearings", cfg["bearings"]), ("inertias", cfg.get("inertias", {})),
               ("couplings", cfg.get("couplings", {}))]
    for kind, entries in located:
        for name, entry in entries.items():
            _check_ref(cfg, "shafts", entry["shaft"], f"{kind}.{name}.shaft", case)
            _check_station(cfg, entry["shaft"], entry["station"], f"{kind}.{name}.station", case)
            if "to" in entry:
                other = entry["to"]
                _check_ref(cfg, "shafts", other["shaft"], f"{kind}.{name}.to.shaft", case)
                _check_station(cfg, other["shaft"], other["station"], f"{kind}.{name}.to.station",
                               case)
                if other["shaft"] == entry["shaft"]:
                    raise ConfigError(f"{kind}.{name}.to.shaft", other["shaft"],
                                      "must be another shaft than the bearing's own", case)
            if "material" in entry:
                _check_ref(cfg, "materials", entry["material"], f"{kind}.{name}.material", case)
    for name, disk in cfg.get("disks", {}).items():
        given = all(k in disk for k in ("mass", "polar_inertia", "diametral_inertia"))
        geometric = all(k in disk for k in ("width", "outer_diameter", "material"))
        if not (given or geometric):
            raise ConfigError(f"disks.{name}", sorted(disk), "give mass, polar_inertia and "
                              "diametral_inertia, or width, outer_diameter and material", case)
    for name, bearing in cfg["bearings"].items():
        for part in ("stiffness", "damping"):
            _check_six_by_six(bearing.get(part, {}), f"bearings.{name}.{part}", case)
    check_damping(cfg, case)
    for key in ("input", "output"):
        ref = cfg["operating"][key]
        _check_ref(cfg, "shafts", ref["shaft"], f"operating.{key}.shaft", case)
        _check_station(cfg, ref["shaft"], ref["station"], f"operating.{key}.station", case)
    for name, gear in cfg["gears"].items():
        _check_gear(name, gear, case)
    for name, mesh in cfg["meshes"].items():
        _check_mesh(cfg, name, mesh, Path(base_dir), case)
    flanks = {name: mesh.get("flank", "drive") for name, mesh in cfg["meshes"].items()}
    first = next(iter(flanks))
    for name, flank in flanks.items():
        if flank != flanks[first]:
            raise ConfigError(f"meshes.{name}.flank", flank,
                              f"differs from meshes.{first}.flank ({flanks[first]!r}): the flank "
                              "follows the sense of the torque, which reverses on every mesh of "
                              "the train at once (coast: the input torque opposes the rotation)",
                              case)
    torques = shaft_torques(cfg, 1.0, case=case)
    output = cfg["operating"]["output"]["shaft"]
    if output not in torques:
        raise ConfigError("operating.output.shaft", output,
                          "no chain of meshes leads from the input shaft to this shaft", case)
    names = [b["name"] for b in cfg["operating"]["speeds_rpm"]]
    for i, block in enumerate(cfg["operating"]["speeds_rpm"]):
        path = f"operating.speeds_rpm[{i}]"
        if block["name"] in names[:i]:
            raise ConfigError(f"{path}.name", block["name"], "speed block names must be unique",
                              case)
        has_range = all(k in block for k in ("start", "stop", "num"))
        if has_range == ("values" in block):
            raise ConfigError(path, block, "give either start, stop and num, or values", case)
        if has_range and block["stop"] < block["start"]:
            raise ConfigError(f"{path}.stop", block["stop"],
                              f"must not be below start ({block['start']} rpm)", case)
    _check_report(cfg, case)
    _check_ste_settings(cfg, Path(base_dir), case)
    from pipeline.model import check_supports

    check_supports(cfg, case)


def _check_six_by_six(terms: Mapping, path: str, case: str | None) -> None:
    if "matrix" not in terms:
        return
    matrix = np.asarray(terms["matrix"], float)
    if not np.allclose(matrix, matrix.T, rtol=1e-9, atol=1e-9 * np.abs(matrix).max()):
        raise ConfigError(f"{path}.matrix", terms["matrix"], "a 6×6 matrix must be symmetric",
                          case)
    if np.linalg.eigvalsh(matrix).min() < -1e-9 * max(np.abs(matrix).max(), 1e-300):
        raise ConfigError(f"{path}.matrix", terms["matrix"],
                          "must be positive semi-definite (no negative eigenvalue)", case)
    extra = sorted(set(terms) - {"matrix"})
    if extra:
        raise ConfigError(path, sorted(terms), f"give a matrix or terms, not both ({extra})", case)


def _check_gear(name: str, gear: Mapping, case: str | None) -> None:
    path = f"gears.{name}"
    kind = gear["kind"]
    if kind == "spur" and gear.get("helix_angle_deg", 0.0) != 0.0:
        raise ConfigError(f"{path}.helix_angle_deg", gear["helix_angle_deg"],
                          "a spur gear has no helix angle (use kind: helical)", case)
    if kind == "helical":
        if gear.get("helix_angle_deg", 0.0) <= 0.0:
            raise ConfigError(f"{path}.helix_angle_deg", gear.get("helix_angle_deg", 0.0),
                              "a helical gear needs a helix angle > 0", case)
        if gear.get("hand", "none") == "none":
            raise ConfigError(f"{path}.hand", "none", "a helical gear needs hand: left or right",
                              case)
    if kind == "spiral_bevel" and gear.get("spiral_angle_deg", 0.0) > 0.0 and gear.get(
        "hand", "none"
    ) == "none":
        raise ConfigError(f"{path}.hand", "none",
                          "a spiral bevel gear needs hand: left or right", case)
    root_diameter = gear["module"] * (gear["teeth"] - 2 * gear.get("dedendum_coefficient", 1.25))
    if kind != "spiral_bevel" and gear.get("bore_diameter", 0.0) >= root_diameter:
        raise ConfigError(f"{path}.bore_diameter", gear["bore_diameter"],
                          f"must be smaller than the root diameter ({root_diameter:.5g} m)", case)


def mesh_is_bevel(cfg: Mapping, mesh: Mapping) -> bool:
    """True for a spiral-bevel pair."""
    return cfg["gears"][mesh["driver"]]["kind"] == "spiral_bevel"


def _check_mesh(cfg, name: str, mesh: Mapping, base_dir: Path, case: str | None) -> None:
    path = f"meshes.{name}"
    for role in ("driver", "driven"):
        _check_ref(cfg, "gears", mesh[role], f"{path}.{role}", case)
    if mesh["driver"] == mesh["driven"]:
        raise ConfigError(f"{path}.driven", mesh["driven"], "a gear cannot mesh with itself", case)
    g1, g2 = cfg["gears"][mesh["driver"]], cfg["gears"][mesh["driven"]]
    if g1["shaft"] == g2["shaft"]:
        raise ConfigError(f"{path}.driven", mesh["driven"],
                          f"both gears are on shaft '{g1['shaft']}'", case)
    if g1["kind"] != g2["kind"]:
        raise ConfigError(f"{path}.driven", mesh["driven"],
                          f"a {g1['kind']} gear cannot mesh with a {g2['kind']} gear", case)
    for key in ("module", "pressure_angle_deg"):
        if not math.isclose(g1[key], g2[key], rel_tol=1e-9):
            raise ConfigError(f"gears.{mesh['driven']}.{key}", g2[key],
                              f"differs from its mate '{mesh['driver']}' ({g1[key]}) in mesh "
                              f"'{name}'", case)
    angle_key = "spiral_angle_deg" if g1["kind"] == "spiral_bevel" else "helix_angle_deg"
    if not math.isclose(g1.get(angle_key, 0.0), g2.get(angle_key, 0.0), rel_tol=1e-9,
                        abs_tol=1e-12):
        raise ConfigError(f"gears.{mesh['driven']}.{angle_key}", g2.get(angle_key),
                          f"differs from its mate '{mesh['driver']}' in mesh '{name}'", case)
    if g1.get(angle_key, 0.0) > 0 and g1.get("hand") == g2.get("hand"):
        raise ConfigError(f"gears.{mesh['driven']}.hand", g2.get("hand"),
                          f"external mates need opposite hands (mesh '{name}')", case)
    if g1["kind"] == "spiral_bevel":
        _check_bevel_placement(cfg, name, g1, g2, mesh, case)
    else:
        _check_cylindrical_placement(cfg, name, g1, g2, mesh, case)
    _check_excitation(cfg, name, mesh, base_dir, case)
    if "misalignment" in mesh:
        if mesh["excitation"]["method"] == "analytic":
            raise ConfigError(f"{path}.misalignment", mesh["misalignment"],
                              "with the analytic excitation give the misalignment as "
                              f"{path}.excitation.misalignment (the tooth contact and the slices "
                              "both use it)", case)
        if mesh.get("slices", 1) < 2:
            raise ConfigError(f"{path}.misalignment", mesh["misalignment"],
                              f"needs {path}.slices ≥ 2: a single-point mesh carries no load "
                              "distribution across the face", case)


def _check_cylindrical_placement(cfg, name, g1, g2, mesh, case) -> None:
    a1 = unit_vector(cfg["shafts"][g1["shaft"]]["axis"], "axis")
    a2 = unit_vector(cfg["shafts"][g2["shaft"]]["axis"], "axis")
    if np.linalg.norm(np.cross(a1, a2)) > 1e-6:
        raise ConfigError(f"shafts.{g2['shaft']}.axis", cfg["shafts"][g2["shaft"]]["axis"],
                          f"cylindrical mesh '{name}' needs parallel shaft axes", case)
    c1 = station_position(cfg, g1["shaft"], g1["station"])
    c2 = station_position(cfg, g2["shaft"], g2["station"])
    offset = c2 - c1
    axial = float(offset @ a1)
    distance = float(np.linalg.norm(offset - axial * a1))
    beta = math.radians(g1.get("helix_angle_deg", 0.0))
    expected = geometry.operating_centre_distance(
        g1["teeth"], g2["teeth"], g1["module"], g1.get("profile_shift", 0.0),
        g2.get("profile_shift", 0.0), math.radians(g1["pressure_angle_deg"]), beta,
    )
    tolerance = max(1e-5, 1e-4 * expected)
    if abs(distance - expected) > tolerance:
        raise ConfigError(
            f"gears.{mesh['driven']}.station", g2["station"],
            f"mesh '{name}': the centre distance from the shaft positions is {distance:.6g} m, "
            f"but the gears need {expected:.6g} m (module, teeth, profile shifts; tolerance "
            f"{tolerance:.2g} m)", case,
        )
    half_face = 0.5 * min(g1["face_width"], g2["face_width"])
    if abs(axial) > half_face:
        raise ConfigError(
            f"gears.{mesh['driven']}.station", g2["station"],
            f"mesh '{name}': the gear centres are {abs(axial):.4g} m apart along the axis, more "
            f"than half the face width ({half_face:.4g} m)", case,
        )


def bevel_apex(cfg: Mapping, g1: Mapping, g2: Mapping) -> tuple[np.ndarray, float]:
    """Pitch apex (closest point of the two shaft axes) [m] and the axes' distance there [m]
    (:func:`pipeline.gears.geometry.axes_intersection` of the configured origins and axes;
    ValueError for parallel axes, which :func:`check_case` refuses first)."""
    s1, s2 = cfg["shafts"][g1["shaft"]], cfg["shafts"][g2["shaft"]]
    return geometry.axes_intersection(s1["origin"], s1["axis"], s2["origin"], s2["axis"])


def bevel_shaft_angle(cfg: Mapping, g1: Mapping, g2: Mapping) -> float:
    """Shaft angle Σ [rad] between the two axes, each oriented from the apex to its gear."""
    apex, _ = bevel_apex(cfg, g1, g2)
    u1 = station_position(cfg, g1["shaft"], g1["station"]) - apex
    u2 = station_position(cfg, g2["shaft"], g2["station"]) - apex
    return float(np.arccos(np.clip(u1 @ u2 / (np.linalg.norm(u1) * np.linalg.norm(u2)), -1, 1)))


def _check_bevel_placement(cfg, name, g1, g2, mesh, case) -> None:
    if g1["face_width"] != g2["face_width"]:
        raise ConfigError(f"gears.{mesh['driven']}.face_width", g2["face_width"],
                          f"bevel mesh '{name}': both members need the same face width (the "
                          f"mean point R_m = R_e − b/2 is common, ISO 23509), the driver has "
                          f"{g1['face_width']:g} m", case)
    from pipeline.fem.builder import APEX_TOLERANCE  # deferred: loads scipy.sparse

    a1 = unit_vector(cfg["shafts"][g1["shaft"]]["axis"], "axis")
    a2 = unit_vector(cfg["shafts"][g2["shaft"]]["axis"], "axis")
    if np.linalg.norm(np.cross(a1, a2)) < 1e-6:
        raise ConfigError(f"shafts.{g2['shaft']}.axis", cfg["shafts"][g2["shaft"]]["axis"],
                          f"bevel mesh '{name}' needs intersecting, non-parallel axes", case)
    apex, gap = bevel_apex(cfg, g1, g2)
    tolerance = APEX_TOLERANCE
    if gap > tolerance:
        raise ConfigError(f"shafts.{g2['shaft']}.origin", cfg["shafts"][g2["shaft"]]["origin"],
                          f"bevel mesh '{name}': the shaft axes miss each other by {gap:.4g} m "
                          f"(they must intersect at the pitch apex; hypoid offsets are not "
                          f"supported)", case)
    sigma = bevel_shaft_angle(cfg, g1, g2)
    _, mean_cone = geometry.bevel_cone_distances(g1["teeth"], g2["teeth"], g1["module"],
                                                 g1["face_width"], sigma)
    delta = geometry.bevel_pitch_angles(g1["teeth"], g2["teeth"], sigma)
    for gear_name, gear, pitch_angle in ((mesh["driver"], g1, delta[0]),
                                          (mesh["driven"], g2, delta[1])):
        node = station_position(cfg, gear["shaft"], gear["station"])
        distance = float(np.linalg.norm(node - apex))
        expected = mean_cone * math.cos(pitch_angle)
        if abs(distance - expected) > tolerance:
            raise ConfigError(
                f"gears.{gear_name}.station", gear["station"],
                f"bevel mesh '{name}': the gear node is {distance:.6g} m from the pitch apex but "
                f"the mean point's foot on the axis is at R_m cos δ = {expected:.6g} m "
                f"(tolerance {tolerance:g} m)", case,
            )


ANALYTIC_KEYS = {"method", "modifications", "misalignment", "slices", "contact_model",
                 "coupling_length"}
SYNTHETIC_KEYS = {"method", "mean_stiffness", "harmonics", "waveform"}
TABLE_KEYS = {"method", "file", "angle_span", "interpolation"}
#: keys the schema fills in with defaults whatever the method
_DEFAULTED_KEYS = {"harmonics", "waveform", "angle_span", "interpolation"}


def _check_excitation(cfg, name: str, mesh: Mapping, base_dir: Path, case: str | None) -> None:
    path = f"meshes.{name}.excitation"
    excitation = mesh["excitation"]
    method = excitation["method"]
    allowed = {"synthetic": SYNTHETIC_KEYS, "table": TABLE_KEYS, "analytic": ANALYTIC_KEYS}[method]
    extra = sorted(set(excitation) - allowed - _DEFAULTED_KEYS)
    if extra:
        raise ConfigError(path, sorted(excitation),
                          f"keys {extra} do not belong to method '{method}'", case)
    if method == "synthetic":
        if "mean_stiffness" not in excitation:
            raise ConfigError(f"{path}.mean_stiffness", None,
                              "method synthetic needs mean_stiffness (N/m)", case)
        orders = [h["order"] for h in excitation.get("harmonics", [])]
        if len(set(orders)) != len(orders):
            raise ConfigError(f"{path}.harmonics", orders, "each order may appear once", case)
        total = sum(h["amplitude"] for h in excitation.get("harmonics", []))
        if total >= 1.0:
            raise ConfigError(f"{path}.harmonics", excitation["harmonics"],
                              f"relative amplitudes sum to {total:.3g} ≥ 1: the stiffness could "
                              f"become zero or negative", case)
    elif method == "table":
        if "file" not in excitation:
            raise ConfigError(f"{path}.file", None, "method table needs a file", case)
    else:
        for role in ("driver", "driven"):
            errors = excitation.get("modifications", {}).get(role, {}).get("pitch_errors", [])
            teeth = cfg["gears"][mesh[role]]["teeth"]
            if errors and len(errors) != teeth:
                raise ConfigError(f"{path}.modifications.{role}.pitch_errors", errors,
                                  f"needs one value per tooth ({teeth})", case)


def _check_report(cfg: Mapping, case: str | None) -> None:
    bearings = cfg.get("report", {}).get("bearings", "all")
    if bearings != "all":
        for i, name in enumerate(bearings):
            _check_ref(cfg, "bearings", name, f"report.bearings[{i}]", case)


def _check_ste_settings(cfg: Mapping, base_dir: Path, case: str | None) -> None:
    """Grid and torque-range checks that need the whole case (tables, points per period)."""
    from pipeline.excitation import table as ste_table  # deferred: loads scipy.interpolate

    points = cfg["ste"]["points_per_period"]
    step = cfg["ste"]["relative_torque_step"]
    ratios = mesh_torque_ratios(cfg, case=case)
    for name, mesh in cfg["meshes"].items():
        excitation = mesh["excitation"]
        if excitation["method"] == "synthetic":
            top = max([h["order"] for h in excitation.get("harmonics", [])], default=0)
            if 2 * top >= points:
                raise ConfigError("ste.points_per_period", points,
                                  f"too few for harmonic order {top} of mesh '{name}' (need more "
                                  f"than {2 * top})", case)
        elif excitation["method"] == "analytic":
            _check_analytic(cfg, name, mesh, ratios[name], step, case)
        elif excitation["method"] == "table":
            file_path = resolve_path(excitation["file"], base_dir)
            key = f"meshes.{name}.excitation.file"
            driver = cfg["gears"][mesh["driver"]]
            try:
                table = ste_table.read_ste_table(file_path, driver["teeth"],
                                                 excitation.get("angle_span", "mesh_period"),
                                                 excitation.get("interpolation", "spline"))
            except ste_table.TableError as exc:
                raise ConfigError(key, excitation["file"], str(exc), case) from exc
            for torque in cfg["operating"]["torques"]:
                pinion = torque * ratios[name]
                low, high = pinion * (1 - step), pinion * (1 + step)
                if low < table.torques[0] - 1e-9 or high > table.torques[-1] + 1e-9:
                    raise ConfigError(
                        "operating.torques", cfg["operating"]["torques"],
                        f"input torque {torque:g} N·m puts {low:.6g}–{high:.6g} N·m on the "
                        f"driver of mesh '{name}', outside the table range "
                        f"{table.torques[0]:g}–{table.torques[-1]:g} N·m of {excitation['file']}"
                        " (no extrapolation)", case,
                    )


def _check_analytic(cfg, name: str, mesh: Mapping, ratio: float, step: float,
                    case: str | None) -> None:
    """Run the analytic tooth model on a few positions at the extreme torques, so that
    impossible geometry or modifications fail here, before any job."""
    from pipeline.ste import analytic_pair

    piece = {"mesh": name, "mesh_config": mesh,
             "gears": {role: cfg["gears"][mesh[role]] for role in ("driver", "driven")},
             "materials": {role: cfg["materials"][cfg["gears"][mesh[role]]["material"]]
                           for role in ("driver", "driven")}}
    if mesh_is_bevel(cfg, mesh):
        piece["shaft_angle_deg"] = math.degrees(
            bevel_shaft_angle(cfg, cfg["gears"][mesh["driver"]], cfg["gears"][mesh["driven"]]))
    torques = [min(cfg["operating"]["torques"]) * ratio * (1 - step),
               max(cfg["operating"]["torques"]) * ratio * (1 + step)]
    from pipeline.gears.analytic import loaded_ste  # deferred: the tooth-contact model

    try:
        pair, options = analytic_pair(piece)
        loaded_ste(pair, torques, np.linspace(0.0, 2 * np.pi / pair.teeth[0], 4,
                                              endpoint=False), options)
    except ModificationError as exc:
        raise ConfigError(f"meshes.{name}.excitation.modifications",
                          mesh["excitation"].get("modifications", {}), str(exc), case) from None
    except (GearGeometryError, ValueError) as exc:
        raise ConfigError(f"gears.{mesh['driver']}", mesh["driver"],
                          f"mesh '{name}': {exc}", case) from None


def resolve_path(name: str | Path, base_dir: str | Path) -> Path:
    """A file name of the study, resolved against the study's folder when relative."""
    path = Path(name)
    return path if path.is_absolute() else (Path(base_dir) / path).resolve()


# --------------------------------------------------------------------------------------------
# Torque flow through the gear train
# --------------------------------------------------------------------------------------------


def shaft_torques(cfg: Mapping, input_torque: float, case: str | None = None) -> dict[str, float]:
    """Mean torque [N·m] carried by each shaft reached from the input through the meshes.

    The input torque is carried through the gear ratios without losses: across mesh m the
    driven shaft carries T_driver · z_driven / z_driver. A shaft must be reached once (series
    trains; a torque split between parallel paths is statically indeterminate and refused).

    Raises
    ------
    ConfigError
        A mesh whose driver is not fed by the input, or a shaft reached twice.
    """
    torques = {cfg["operating"]["input"]["shaft"]: float(input_torque)}
    pending = dict(cfg["meshes"])
    while pending:
        progress = False
        for name, mesh in list(pending.items()):
            g1, g2 = cfg["gears"][mesh["driver"]], cfg["gears"][mesh["driven"]]
            if g1["shaft"] in torques:
                if g2["shaft"] in torques:
                    raise ConfigError(f"meshes.{name}.driven", mesh["driven"],
                                      f"shaft '{g2['shaft']}' is already driven through another "
                                      f"path (torque splits and loops are not supported)", case)
                torques[g2["shaft"]] = torques[g1["shaft"]] * g2["teeth"] / g1["teeth"]
                del pending[name]
                progress = True
        if not progress:
            name, mesh = next(iter(pending.items()))
            raise ConfigError(f"meshes.{name}.driver", mesh["driver"],
                              f"the driver's shaft '{cfg['gears'][mesh['driver']]['shaft']}' is "
                              f"not driven from the input shaft (power flows from driver to "
                              f"driven)", case)
    return torques


def shaft_spin_senses(cfg: Mapping, case: str | None = None) -> dict[str, int]:
    """Sign (+1/−1) of each shaft's spin about its own axis vector when the input turns in
    ``operating.rotation``, from the rolling kinematics of the meshes (no finite elements).

    Parallel cylindrical axes (external mesh): the pitch cylinders roll without slip, so the
    spins about a common axis direction are opposite: sense₂ = −sense₁ sign(a₁·a₂). Bevel
    pair: the pitch cones roll about their common generator, so the relative angular velocity
    ω₁ − ω₂ lies along it, between the apex-to-gear directions u₁, u₂; with ωᵢ = Ωᵢ uᵢ that
    needs Ω₁ and Ω₂ of opposite signs about the uᵢ: sense₂ = −sense₁ sign(a₁·u₁) sign(a₂·u₂).
    (The model stage gets the same signs from the mesh vectors, ``BuiltModel.drive_sense``;
    the two derivations are compared in tests/test_face_stage.py.)
    """
    op = cfg["operating"]
    senses = {op["input"]["shaft"]: 1 if op.get("rotation", "positive") == "positive" else -1}
    pending = dict(cfg["meshes"])
    while pending:
        ready = [n for n, m in pending.items() if cfg["gears"][m["driver"]]["shaft"] in senses]
        if not ready:
            shaft_torques(cfg, 1.0, case=case)   # raises the ConfigError naming the mesh
            break
        for name in ready:
            mesh = pending.pop(name)
            g1, g2 = cfg["gears"][mesh["driver"]], cfg["gears"][mesh["driven"]]
            a1 = unit_vector(cfg["shafts"][g1["shaft"]]["axis"], f"shafts.{g1['shaft']}.axis")
            a2 = unit_vector(cfg["shafts"][g2["shaft"]]["axis"], f"shafts.{g2['shaft']}.axis")
            if mesh_is_bevel(cfg, mesh):
                apex, _ = bevel_apex(cfg, g1, g2)
                u1 = station_position(cfg, g1["shaft"], g1["station"]) - apex
                u2 = station_position(cfg, g2["shaft"], g2["station"]) - apex
                sign = -np.sign(a1 @ u1) * np.sign(a2 @ u2)
            else:
                sign = -np.sign(a1 @ a2)
            senses[g2["shaft"]] = int(senses[g1["shaft"]] * sign)
    return senses


def helix_sense(cfg: Mapping, mesh: Mapping, case: str | None = None) -> int:
    """``GearPairSpec.helix_sense`` of a mesh (see there): the driver's hand (+1 right, −1
    left; +1 for straight teeth) times the sign of the driver shaft's spin about its axis
    vector (:func:`shaft_spin_senses`), so that the analytic model's face coordinate runs along
    +a₁, as the lead slope, the misalignment and the mesh element's slices do."""
    g1 = cfg["gears"][mesh["driver"]]
    hand = {"right": 1, "left": -1}.get(g1.get("hand", "none"), 1)
    return int(hand * shaft_spin_senses(cfg, case)[g1["shaft"]])


def mesh_torque_ratios(cfg: Mapping, case: str | None = None) -> dict[str, float]:
    """Driver torque per unit input torque for each mesh, 1."""
    per_unit = shaft_torques(cfg, 1.0, case=case)
    return {name: per_unit[cfg["gears"][mesh["driver"]]["shaft"]]
            for name, mesh in cfg["meshes"].items()}


# --------------------------------------------------------------------------------------------
# Slices: what each stage reads
# --------------------------------------------------------------------------------------------


def ste_slice(case: Case, mesh: str, torque_label: str) -> dict:
    """Config slice of the ``ste`` stage for one mesh at one input torque.

    It holds exactly what the stage reads: the mesh, its two gears and their materials, the
    driver torque derived from the input torque (so an edit elsewhere in the train reruns the
    job only if it changes that torque), and the ``ste`` settings. Table files enter by their
    content hash.
    """
    cfg = case.config
    # what the ste stage reads of the mesh: its gears, excitation and element slice count
    # (clocking, damping, flank and the element's misalignment belong to later stages)
    mesh_cfg = {k: copy.deepcopy(v) for k, v in cfg["meshes"][mesh].items()
                if k in ("driver", "driven", "excitation", "slices")}
    gears = {role: copy.deepcopy(cfg["gears"][mesh_cfg[role]]) for role in ("driver", "driven")}
    materials = {role: copy.deepcopy(cfg["materials"][gears[role]["material"]])
                 for role in ("driver", "driven")}
    torque = case.torque(torque_label)
    ratio = mesh_torque_ratios(cfg, case=case.name)[mesh]
    piece = {
        "mesh": mesh,
        "mesh_config": mesh_cfg,
        "gears": gears,
        "materials": materials,
        "input_torque": torque,
        "driver_torque": torque * ratio,
        "ste_settings": copy.deepcopy(cfg["ste"]),
    }
    if mesh_cfg["excitation"]["method"] == "analytic" and not mesh_is_bevel(cfg, mesh_cfg):
        piece["helix_sense"] = helix_sense(cfg, mesh_cfg, case.name)
    if mesh_is_bevel(cfg, mesh_cfg):
        piece["shaft_angle_deg"] = math.degrees(
            bevel_shaft_angle(cfg, gears["driver"], gears["driven"])
        )
    if mesh_cfg["excitation"]["method"] == "table":
        path = resolve_path(mesh_cfg["excitation"]["file"], case.base_dir)
        piece["table_sha256"] = hashlib.sha256(path.read_bytes()).hexdigest()
    return piece


def stiffness_slice(case: Case, mesh: str, torque_label: str) -> dict:
    """Config slice of the ``stiffness`` stage: the same as the ``ste`` stage reads."""
    return ste_slice(case, mesh, torque_label)


#: Keys of a case the ``model`` stage reads (meshes without their excitation: the mean
#: stiffness comes from the stiffness stage's files; of ``damping`` only the mesh ratio, the
#: group damping is the basis stage's, :data:`BASIS_DAMPING_KEYS`).
MODEL_KEYS = ("materials", "shafts", "gears", "disks", "bearings", "couplings", "inertias")

#: ``damping`` keys of the ``basis`` stage (group damping of the whole train)
BASIS_DAMPING_KEYS = ("modal_ratio", "rayleigh_stiffness", "rayleigh_mass")


#: the band's top speed is the sweep's top speed rounded up to a multiple of this [rpm]:
#: refining or extending a sweep within it reruns no basis stage (and so no existing response)
DAMPING_BAND_STEP_RPM = 1000.0


def damping_band(config: Mapping) -> dict:
    """What the basis stage needs to place its band (modes and modal-ratio fit)
    (:func:`pipeline.modal.eigen.band_top`): the top input speed of the sweep rounded up to a
    multiple of :data:`DAMPING_BAND_STEP_RPM` [rpm] (the fit is a property of the structure;
    the band only has to cover the sweep's mesh lines, with margin), the response's mesh
    harmonics and ``modal.max_frequency`` (None when not given)."""
    top = max(max(speed_block(b).speeds_rpm) for b in config["operating"]["speeds_rpm"])
    top = DAMPING_BAND_STEP_RPM * math.ceil(top / DAMPING_BAND_STEP_RPM)
    return {"top_speed_rpm": float(top), "harmonics": int(config["solver"]["harmonics"]),
            "max_frequency": config.get("modal", {}).get("max_frequency")}


def mesh_lead_terms(mesh: Mapping) -> list[float]:
    """[C_β,1 + C_β,2, f_Hβ,1 + f_Hβ,2, f_ma] [m] of a mesh distributed over the face width:
    the lead crowning and helix slope of both gears and the misalignment of the analytic
    excitation, or ``meshes.<name>.misalignment`` for the other methods."""
    excitation = mesh.get("excitation", {})
    if excitation.get("method") != "analytic":
        return [0.0, 0.0, float(mesh.get("misalignment", 0.0))]
    mods = excitation.get("modifications", {})
    crown = sum(mods.get(r, {}).get("lead_crowning", 0.0) for r in ("driver", "driven"))
    slope = sum(mods.get(r, {}).get("helix_slope", 0.0) for r in ("driver", "driven"))
    return [float(crown), float(slope), float(excitation.get("misalignment", 0.0))]


def model_slice(case: Case, torque_label: str) -> dict:
    """Config slice of the ``model`` stage for one case at one input torque (a mesh with
    ``slices`` ≥ 2 carries its lead terms as ``lead``, :func:`mesh_lead_terms`)."""
    config = case.config
    piece = {key: copy.deepcopy(config.get(key, {})) for key in MODEL_KEYS}
    piece["damping"] = {k: v for k, v in config.get("damping", {}).items()
                        if k not in BASIS_DAMPING_KEYS}
    piece["meshes"] = {name: {k: v for k, v in mesh.items()
                              if k not in ("excitation", "clocking_deg")}
                       for name, mesh in config["meshes"].items()}
    for name, mesh in config["meshes"].items():
        if mesh.get("slices", 1) > 1:
            piece["meshes"][name]["lead"] = mesh_lead_terms(mesh)
    operating = config["operating"]
    piece["operating"] = {k: copy.deepcopy(operating[k]) for k in ("input", "output", "rotation")
                          if k in operating}
    return {"case": case.name, "input_torque": case.torque(torque_label), "case_config": piece}


def basis_slice(case: Case, torque_label: str) -> dict:
    """Config slice of the ``basis`` stage: the group damping keys (``damping.modal_ratio``,
    ``damping.rayleigh_stiffness``), the band (:func:`damping_band`) and ``modal.num_modes``;
    the model comes from the model file."""
    damping = case.config.get("damping", {})
    return {"case": case.name, "torque": torque_label,
            "damping": {k: damping[k] for k in BASIS_DAMPING_KEYS if k in damping},
            "band": damping_band(case.config),
            "num_modes": case.config.get("modal", {}).get("num_modes")}


def modes_slice(case: Case, torque_label: str) -> dict:
    """Config slice of the ``modes`` stage: the modal settings, the sweep's speed blocks (for
    the default frequency limit, the Campbell range and the critical-speed window) and the
    number of mesh harmonics of the response; the model comes from the model file alone, so
    an edit of the train reruns this stage only through a changed model file."""
    return {"case": case.name, "torque": torque_label,
            "modal": copy.deepcopy(case.config["modal"]),
            "speeds_rpm": copy.deepcopy(case.config["operating"]["speeds_rpm"]),
            "harmonics": case.config["solver"]["harmonics"]}


def response_slice(case: Case, torque_label: str, block: str) -> dict:
    """Config slice of the ``response`` stage: one speed block, the solver and modal
    settings and the mesh clocking angles (``meshes.<name>.clocking_deg``, which change no
    matrix); the model comes from the model file alone."""
    blocks = {b["name"]: b for b in case.config["operating"]["speeds_rpm"]}
    return {"case": case.name, "torque": torque_label,
            "block": copy.deepcopy(blocks[block]),
            "solver": copy.deepcopy(case.config["solver"]),
            "modal": {k: v for k, v in case.config["modal"].items() if k == "max_frequency"},
            "clocking_deg": {name: float(mesh["clocking_deg"])
                             for name, mesh in case.config["meshes"].items()
                             if mesh.get("clocking_deg", 0.0)}}


def spectra_slice(case: Case, torque_label: str, block: str) -> dict:
    """Config slice of the ``spectra`` stage: its settings (the response file carries the
    rest)."""
    return {"case": case.name, "torque": torque_label, "block": block,
            "spectra": copy.deepcopy(case.config["spectra"])}


def table_file(case: Case, mesh: str) -> list[str]:
    """The STE table file of a mesh (as a one-element list), or ``[]`` for other methods."""
    excitation = case.config["meshes"][mesh]["excitation"]
    if excitation["method"] != "table":
        return []
    path = resolve_path(excitation["file"], case.base_dir)
    try:  # relative to the working folder when inside it, so a copied run folder stays valid
        return [str(path.relative_to(Path.cwd().resolve()))]
    except ValueError:
        return [str(path)]
