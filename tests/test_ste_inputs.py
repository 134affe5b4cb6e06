"""Typed inputs of the ste stage (pipeline.study.ste_inputs, pipeline.study.pair): the config
turned once into frozen dataclasses in SI, with the schema's defaults (issue #12)."""

from __future__ import annotations

import ast
import copy
import dataclasses
import math
from collections import defaultdict

import pytest

from pipeline.config.load import DEFAULT_CONFIG_PATH, load_schema, load_yaml, validate_schema
from pipeline.gears.spec import STEOptions
from pipeline.provenance import PACKAGE_DIR
from pipeline.study.cases import prepare_study
from pipeline.study.pair import AnalyticExcitation
from pipeline.study.slices import ste_slice
from pipeline.study.ste_inputs import (
    SteInputs,
    SyntheticExcitation,
    TableExcitation,
    measuring_geometry,
    ste_inputs,
    table_excitation,
)

EXCITATION = load_schema()["$defs"]["excitation"]["properties"]
HARMONIC = load_schema()["$defs"]["harmonic"]["properties"]


@pytest.fixture(scope="module")
def study():
    return prepare_study(load_yaml(DEFAULT_CONFIG_PATH), DEFAULT_CONFIG_PATH.parent)


@pytest.fixture(scope="module")
def inputs(study):
    """(case, mesh) → (config slice, typed inputs) of every mesh of the default study."""
    out = {}
    for name in ("optimal", "realistic", "designed"):
        case = study.case(name)
        for mesh in case.meshes:
            piece = ste_slice(case, mesh, "955")
            out[name, mesh] = piece, ste_inputs(piece)
    return out


def _walk(value, path="inputs"):
    """(path, value) of every value reachable from a dataclass through fields and tuples."""
    yield path, value
    if dataclasses.is_dataclass(value):
        for f in dataclasses.fields(value):
            yield from _walk(getattr(value, f.name), f"{path}.{f.name}")
    elif isinstance(value, tuple):
        for i, item in enumerate(value):
            yield from _walk(item, f"{path}[{i}]")


def test_the_default_study_has_each_method(inputs):
    """The cases below exercise synthetic and analytic meshes, cylindrical and bevel."""
    methods = {(typed.method, typed.geometry.kind) for _, typed in inputs.values()}
    assert {("synthetic", "spur"), ("synthetic", "spiral_bevel"), ("analytic", "spur"),
            ("analytic", "spiral_bevel")} <= methods


def test_inputs_are_frozen_and_hold_no_dict(inputs):
    """Invariant: every dataclass of the inputs is frozen (assignment raises) and no dict or
    list is left anywhere in them (the physics never sees a config mapping)."""
    for _, typed in inputs.values():
        assert isinstance(typed, SteInputs)
        for path, value in _walk(typed):
            assert not isinstance(value, dict | list), path
            if dataclasses.is_dataclass(value):
                name = dataclasses.fields(value)[0].name
                with pytest.raises(dataclasses.FrozenInstanceError):
                    setattr(value, name, getattr(value, name))


def test_synthetic_phases_in_rad_and_schema_defaults(study, inputs):
    """Closed form, exact: φ_h = radians(phase_deg) with the schema's phase_deg default where
    the config gives none, and the schema's waveform default (config/config.yaml gives
    neither for the ``optimal`` case)."""
    for (name, mesh), (_, typed) in inputs.items():
        if typed.method != "synthetic":
            continue
        raw = load_yaml(DEFAULT_CONFIG_PATH)
        given = {**raw["meshes"][mesh]["excitation"],
                 **raw["cases"][name]["meshes"][mesh]["excitation"]}
        config = study.case(name).config["meshes"][mesh]["excitation"]
        spec = typed.excitation
        assert isinstance(spec, SyntheticExcitation)
        assert spec.mean_stiffness == config["mean_stiffness"]
        assert spec.orders == tuple(h["order"] for h in config["harmonics"])
        assert spec.amplitudes == tuple(h["amplitude"] for h in config["harmonics"])
        assert spec.phases == tuple(math.radians(h["phase_deg"]) for h in config["harmonics"])
        if name == "optimal":
            assert "waveform" not in given and "phase_deg" not in given["harmonics"][0]
            assert spec.waveform == EXCITATION["waveform"]["default"]
            assert spec.phases == (math.radians(HARMONIC["phase_deg"]["default"]),)
    realistic = inputs["realistic", "spur"][1].excitation
    assert realistic.phases[1:] == (math.radians(30.0), math.radians(60.0))


def test_analytic_angles_in_rad(inputs):
    """Closed form, exact: every angle of the analytic pair is radians() of its config
    value in degrees (pressure, helix, spiral and shaft angles, runout phase)."""
    for piece, typed in inputs.values():
        if typed.method != "analytic":
            continue
        spec = typed.excitation
        assert isinstance(spec, AnalyticExcitation)
        g1 = piece["gears"]["driver"]
        pair = spec.pair
        assert pair.normal_pressure_angle == math.radians(g1["pressure_angle_deg"])
        assert pair.helix_angle == math.radians(g1["helix_angle_deg"])
        mods = piece["mesh_config"]["excitation"]["modifications"]
        for role, micro in zip(("driver", "driven"), pair.micro, strict=True):
            if role in mods:
                assert micro.runout_phase == math.radians(mods[role]["runout_phase_deg"])
        if pair.kind == "spiral_bevel":
            assert pair.shaft_angle == math.radians(piece["shaft_angle_deg"])
            assert pair.mean_spiral_angle == math.radians(g1["spiral_angle_deg"])
            assert not spec.face_resolved  # the virtual pair has no cone geometry on the face
        given = piece["mesh_config"]["excitation"]
        assert spec.options.slices == given.get("slices", STEOptions().slices)


def test_measuring_radius_of_the_spur_pair(inputs):
    """Closed form: r_b1 = (z₁ m / 2) cos α for the spur pinion (z₁ = 31, m = 3.5 mm,
    α = 20°), 1e-12 relative; the typed inputs carry what measuring_geometry gives."""
    piece, typed = inputs["optimal", "spur"]
    assert typed.geometry == measuring_geometry(piece)
    assert typed.geometry.measuring_radius == pytest.approx(
        31 * 0.0035 / 2 * math.cos(math.radians(20.0)), rel=1e-12)
    assert (typed.geometry.driver_teeth, typed.driver_torque) == (31, piece["driver_torque"])


def test_table_defaults_come_from_the_schema():
    """Schema defaults, exact: a table block giving only its file gets the schema's
    angle_span and interpolation from the loader, and the typed excitation carries them."""
    config = copy.deepcopy(load_yaml(DEFAULT_CONFIG_PATH))
    config["meshes"]["spur"]["excitation"] = {"method": "table", "file": "ste.csv"}
    block = validate_schema(config)["meshes"]["spur"]["excitation"]
    spec = table_excitation(block)
    assert spec == TableExcitation(file="ste.csv",
                                   angle_span=EXCITATION["angle_span"]["default"],
                                   interpolation=EXCITATION["interpolation"]["default"])
    assert spec.mesh_periods(31) == 1
    assert dataclasses.replace(spec, angle_span="revolution").mesh_periods(31) == 31


def test_unknown_method_is_refused(inputs):
    """A method the stage does not have is an error, never a silent default."""
    piece = copy.deepcopy(inputs["optimal", "spur"][0])
    piece["mesh_config"]["excitation"]["method"] = "measured"
    with pytest.raises(ValueError, match="measured"):
        ste_inputs(piece)


def test_one_class_of_each_name():
    """Invariant on the code structure (AST, exact): no two classes of the package share a
    name (one of each concept: the ste stage's pair geometry is MeasuringGeometry, the
    finite-element mesh-coupling vector MeshGeometry)."""
    where = defaultdict(list)
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ClassDef):
                where[node.name].append(path.relative_to(PACKAGE_DIR).as_posix())
    assert {name: files for name, files in where.items() if len(files) > 1} == {}
    assert where["MeasuringGeometry"] == ["study/ste_inputs.py"]
