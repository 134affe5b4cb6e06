"""Semantic checks of one merged case: what the JSON schema cannot express.

Names that resolve, stations on their shaft, meshing gears with compatible modules and a
centre distance consistent with their shaft positions and axes, bevel axes through a common
apex, excitation keys of the chosen method, tables that cover the torques, analytic tooth
models that solve at the extreme torques, and supports that hold every shaft. Every problem
is a :class:`pipeline.config.errors.ConfigError` naming the key path, the value and the
reason, raised before any job runs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.canonical import number_label
from pipeline.config.errors import ConfigError
from pipeline.config.load import resolve_path
from pipeline.excitation import table as ste_table
from pipeline.fem import assembly, static
from pipeline.fem.builder import APEX_TOLERANCE
from pipeline.gears import geometry
from pipeline.gears.analytic import loaded_ste
from pipeline.gears.errors import GearGeometryError, ModificationError
from pipeline.study.damping import check_damping
from pipeline.study.layout import (
    bevel_apex,
    bevel_shaft_angle,
    helix_sense,
    mesh_is_bevel,
    mesh_torque_ratios,
    shaft_length,
    shaft_torques,
    station_position,
    unit_vector,
)
from pipeline.study.pair import analytic_excitation
from pipeline.study.speeds import speed_block
from pipeline.study.ste_inputs import synthetic_excitation, table_excitation
from pipeline.study.train import build_drive_train
from pipeline.study.train_spec import train_spec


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
            if section["inner_diameter"] >= section["outer_diameter"]:
                raise ConfigError(
                    f"shafts.{name}.sections[{i}].inner_diameter", section["inner_diameter"],
                    f"must be smaller than outer_diameter ({section['outer_diameter']} m)", case,
                )
    located = [(kind, cfg[kind]) for kind in ("disks", "gears", "bearings", "inertias",
                                              "couplings")]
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
    for name, disk in cfg["disks"].items():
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
    flanks = {name: mesh["flank"] for name, mesh in cfg["meshes"].items()}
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
    if kind == "spur" and gear["helix_angle_deg"] != 0.0:
        raise ConfigError(f"{path}.helix_angle_deg", gear["helix_angle_deg"],
                          "a spur gear has no helix angle (use kind: helical)", case)
    if kind == "helical":
        if gear["helix_angle_deg"] <= 0.0:
            raise ConfigError(f"{path}.helix_angle_deg", gear["helix_angle_deg"],
                              "a helical gear needs a helix angle > 0", case)
        if gear["hand"] == "none":
            raise ConfigError(f"{path}.hand", "none", "a helical gear needs hand: left or right",
                              case)
    if kind == "spiral_bevel" and gear["spiral_angle_deg"] > 0.0 and gear["hand"] == "none":
        raise ConfigError(f"{path}.hand", "none",
                          "a spiral bevel gear needs hand: left or right", case)
    root_diameter = gear["module"] * (gear["teeth"] - 2 * gear["dedendum_coefficient"])
    if kind != "spiral_bevel" and gear["bore_diameter"] >= root_diameter:
        raise ConfigError(f"{path}.bore_diameter", gear["bore_diameter"],
                          f"must be smaller than the root diameter ({root_diameter:.5g} m)", case)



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
    if not math.isclose(g1[angle_key], g2[angle_key], rel_tol=1e-9,
                        abs_tol=1e-12):
        raise ConfigError(f"gears.{mesh['driven']}.{angle_key}", g2[angle_key],
                          f"differs from its mate '{mesh['driver']}' in mesh '{name}'", case)
    if g1[angle_key] > 0 and g1["hand"] == g2["hand"]:
        raise ConfigError(f"gears.{mesh['driven']}.hand", g2["hand"],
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
        if mesh["slices"] < 2:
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
    beta = math.radians(g1["helix_angle_deg"])
    expected = geometry.operating_centre_distance(
        g1["teeth"], g2["teeth"], g1["module"], g1["profile_shift"],
        g2["profile_shift"], math.radians(g1["pressure_angle_deg"]), beta,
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



def _check_bevel_placement(cfg, name, g1, g2, mesh, case) -> None:
    if g1["face_width"] != g2["face_width"]:
        raise ConfigError(f"gears.{mesh['driven']}.face_width", g2["face_width"],
                          f"bevel mesh '{name}': both members need the same face width (the "
                          f"mean point R_m = R_e − b/2 is common, ISO 23509), the driver has "
                          f"{g1['face_width']:g} m", case)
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
        orders = [h["order"] for h in excitation["harmonics"]]
        if len(set(orders)) != len(orders):
            raise ConfigError(f"{path}.harmonics", orders, "each order may appear once", case)
        total = sum(h["amplitude"] for h in excitation["harmonics"])
        if total >= 1.0:
            raise ConfigError(f"{path}.harmonics", excitation["harmonics"],
                              f"relative amplitudes sum to {total:.3g} ≥ 1: the stiffness could "
                              f"become zero or negative", case)
    elif method == "table":
        if "file" not in excitation:
            raise ConfigError(f"{path}.file", None, "method table needs a file", case)
    else:
        for role in ("driver", "driven"):
            micro = excitation.get("modifications", {}).get(role)
            errors = micro["pitch_errors"] if micro is not None else []
            teeth = cfg["gears"][mesh[role]]["teeth"]
            if errors and len(errors) != teeth:
                raise ConfigError(f"{path}.modifications.{role}.pitch_errors", errors,
                                  f"needs one value per tooth ({teeth})", case)


def _check_report(cfg: Mapping, case: str | None) -> None:
    """The report keys of one case (pipeline.stages.report_view): bearings that exist, torques
    among ``operating.torques`` (by result label), speeds within a speed block (start to stop
    within 0.005 rpm), no entry twice."""
    report = cfg["report"]
    for key in ("bearings", "components", "torques", "speeds_rpm"):
        values = report[key]
        if isinstance(values, list):
            for i, value in enumerate(values):
                if value in values[:i]:
                    raise ConfigError(f"report.{key}[{i}]", value, "listed twice", case)
    if report["bearings"] != "all":
        for i, name in enumerate(report["bearings"]):
            _check_ref(cfg, "bearings", name, f"report.bearings[{i}]", case)
    if report["torques"] != "all":
        labels = [number_label(float(t)) for t in cfg["operating"]["torques"]]
        for i, torque in enumerate(report["torques"]):
            if number_label(float(torque)) not in labels:
                raise ConfigError(f"report.torques[{i}]", torque,
                                  f"not an input torque of the case; operating.torques: {labels}"
                                  " N·m", case)
    if report["speeds_rpm"] != "worst":
        ranges = [(float(np.min(b.speeds_rpm)), float(np.max(b.speeds_rpm)))
                  for b in map(speed_block, cfg["operating"]["speeds_rpm"])]
        for i, speed in enumerate(report["speeds_rpm"]):
            if not any(lo - 0.005 <= speed <= hi + 0.005 for lo, hi in ranges):
                shown = ", ".join(f"{lo:g}–{hi:g}" for lo, hi in ranges)
                raise ConfigError(f"report.speeds_rpm[{i}]", speed,
                                  f"outside every speed block of the case ({shown} rpm)", case)


def check_report_study(cases: Mapping[str, Mapping]) -> None:
    """The study-wide report keys over the merged configs of every case (name → config):
    ``report.cases`` and ``report.reference_case`` the same in every case, naming cases that
    exist, no case twice, the reference among the cases shown.

    Raises
    ------
    ConfigError
        On the first problem found.
    """
    names = list(cases)
    first = sorted(names)[0]
    for key in ("cases", "reference_case"):
        value = cases[first]["report"][key]
        for name in names:
            if cases[name]["report"][key] != value:
                raise ConfigError(f"report.{key}", cases[name]["report"][key],
                                  f"a study-wide key: differs from case '{first}' ({value!r}); "
                                  "set it in the base study, not in cases", name)
    report = cases[first]["report"]
    shown = names if report["cases"] == "all" else list(report["cases"])
    if report["cases"] != "all":
        for i, name in enumerate(shown):
            if name not in cases:
                raise ConfigError(f"report.cases[{i}]", name,
                                  f"no case of that name; known cases: {sorted(cases)}")
            if name in shown[:i]:
                raise ConfigError(f"report.cases[{i}]", name, "listed twice")
    reference = report["reference_case"]
    if reference and reference not in shown:
        known = "no case of that name" if reference not in cases else "not among report.cases"
        raise ConfigError("report.reference_case", reference,
                          f"{known}; cases shown: {sorted(shown)}")


def _check_ste_settings(cfg: Mapping, base_dir: Path, case: str | None) -> None:
    """Grid and torque-range checks that need the whole case (tables, points per period)."""
    points = cfg["ste"]["points_per_period"]
    step = cfg["ste"]["relative_torque_step"]
    ratios = mesh_torque_ratios(cfg, case=case)
    for name, mesh in cfg["meshes"].items():
        excitation = mesh["excitation"]
        if excitation["method"] == "synthetic":
            top = max(synthetic_excitation(excitation).orders, default=0)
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
            spec = table_excitation(excitation)
            try:
                table = ste_table.read_ste_table(file_path, driver["teeth"], spec.angle_span,
                                                 spec.interpolation)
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
    impossible geometry or modifications fail here, before any job. The pair is the stage's
    (:func:`pipeline.study.pair.analytic_excitation` of the keys of
    :func:`pipeline.study.slices.ste_slice`, helix sense included)."""
    piece = {"mesh": name, "mesh_config": mesh,
             "gears": {role: cfg["gears"][mesh[role]] for role in ("driver", "driven")},
             "materials": {role: cfg["materials"][cfg["gears"][mesh[role]]["material"]]
                           for role in ("driver", "driven")}}
    if mesh_is_bevel(cfg, mesh):
        piece["shaft_angle_deg"] = math.degrees(
            bevel_shaft_angle(cfg, cfg["gears"][mesh["driver"]], cfg["gears"][mesh["driven"]]))
    else:
        piece["helix_sense"] = helix_sense(cfg, mesh, case)
    torques = [min(cfg["operating"]["torques"]) * ratio * (1 - step),
               max(cfg["operating"]["torques"]) * ratio * (1 + step)]
    try:
        spec = analytic_excitation(piece)
        loaded_ste(spec.pair, torques, np.linspace(0.0, 2 * np.pi / spec.pair.teeth[0], 4,
                                                   endpoint=False), spec.options)
    except ModificationError as exc:
        raise ConfigError(f"meshes.{name}.excitation.modifications",
                          mesh["excitation"].get("modifications", {}), str(exc), case) from None
    except (GearGeometryError, ValueError) as exc:
        raise ConfigError(f"gears.{mesh['driver']}", mesh["driver"],
                          f"mesh '{name}': {exc}", case) from None


def check_supports(config: dict, case: str | None = None) -> None:
    """Refuse a study whose supports leave a shaft free in some direction (before any job).

    The count of zero-energy modes does not depend on the value of a positive mesh
    stiffness, so a nominal k̄ stands in for the stiffness stage's.

    Raises
    ------
    ConfigError
        Naming the bearings key and the free motions.
    """
    nominal = {}
    for name, mesh in config["meshes"].items():
        nominal[name] = mesh["excitation"].get("mean_stiffness", 1.0e9)
    try:
        built = build_drive_train(train_spec(config, case), nominal)
        k = assembly.stiffness_matrix(built.model)
        static.rigid_modes(k, expected=None, dofs=assembly.dof_table(built.model),
                           model=built.model)
    except static.SingularSupportError as exc:
        raise ConfigError("bearings", sorted(config["bearings"]), str(exc), case) from None
