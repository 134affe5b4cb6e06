"""Semantic checks of one merged case: what the JSON schema cannot express.

Names that resolve, stations on their shaft, meshing gears with compatible modules and a
centre distance consistent with their shaft positions and axes, bevel axes through a common
apex, excitation keys of the chosen method, tables that cover the torques, analytic tooth
models that solve at the extreme torques, and supports that hold every shaft. Every problem
is a :class:`pipeline.config.errors.ConfigError` naming the key path, the value and the
reason, raised before any job runs; a message names the key the user most likely got wrong,
the unit and the value that would fit.

What the model accepts with a :class:`ConfigWarning` instead (:func:`check_case` returns them;
:func:`pipeline.study.cases.prepare_study` gathers them in ``Study.warnings``):

- a ground bearing at a gear's station (within half its face width): physically the bearing
  sits beside the gear, and at the gear node the mesh force goes straight into it without
  the shaft bending between gear and bearing, so the load split between the bearings and the
  shaft's transfer path are those of an idler on a fixed pin (legitimate there, wrong for a
  gear between two bearings);
- speed blocks whose ranges overlap (the shared speeds are computed twice);
- a gear undercut by the generating rack whose undercut stays below the active profile.

Two ground bearings at one station of one shaft are refused: in this model they are one
spring of the summed stiffness at one node, which is what the user should write (or move
one): a duplicated bearing doubles the support stiffness silently.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.canonical import number_label
from pipeline.config.errors import ConfigError, ConfigWarning, nearest
from pipeline.config.load import resolve_path
from pipeline.excitation import table as ste_table
from pipeline.fem import assembly, static
from pipeline.fem.builder import APEX_TOLERANCE
from pipeline.fem.frames import local_frame
from pipeline.gears import geometry
from pipeline.gears.analytic import loaded_ste
from pipeline.gears.bevel import virtual_cylindrical_pair
from pipeline.gears.errors import (
    ContactRatioError,
    GearGeometryError,
    InterferenceError,
    ModificationError,
    UndercutError,
)
from pipeline.gears.mesh_geometry import cylindrical_pair_geometry
from pipeline.gears.profile import tooth_profile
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
from pipeline.study.pair import analytic_excitation, analytic_pair
from pipeline.study.speeds import speed_block
from pipeline.study.ste_inputs import synthetic_excitation, table_excitation
from pipeline.study.train import build_drive_train
from pipeline.study.train_spec import stiffness_block, train_spec


def did_you_mean(name: Any, known) -> str:
    """`` (did you mean 'x'?)`` for the closest of ``known`` names (difflib ratio ≥ 0.6), or
    an empty string."""
    phrase = nearest(str(name), [str(k) for k in known])
    return f" ({phrase})" if phrase else ""


def _check_ref(cfg, kind: str, name: Any, path: str, case: str | None) -> None:
    if name not in cfg.get(kind, {}):
        known = sorted(cfg.get(kind, {}))
        raise ConfigError(path, name, f"no {kind[:-1]} of that name{did_you_mean(name, known)}; "
                          f"known {kind}: {known}", case)


def _check_station(cfg, shaft: str, station: float, path: str, case: str | None) -> None:
    length = shaft_length(cfg["shafts"][shaft])
    if not 0.0 <= station <= length + 1e-12:
        raise ConfigError(
            path, station,
            f"station is off shaft '{shaft}' (length {length:g} m from shafts.{shaft}.origin "
            f"along its axis): give a station from 0 to {length:g} m, or lengthen the shaft's "
            "sections", case,
        )


def check_case(cfg: Mapping, base_dir: str | Path = ".",
               case: str | None = None) -> list[ConfigWarning]:
    """Semantic checks of one merged case (what the schema cannot express).

    Returns
    -------
    list of :class:`ConfigWarning`
        What runs but is probably not meant (module docstring).

    Raises
    ------
    ConfigError
        On the first problem found.
    """
    found: list[ConfigWarning] = []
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
    found += _check_bearing_stations(cfg, case)
    check_damping(cfg, case)
    for key in ("input", "output"):
        ref = cfg["operating"][key]
        _check_ref(cfg, "shafts", ref["shaft"], f"operating.{key}.shaft", case)
        _check_station(cfg, ref["shaft"], ref["station"], f"operating.{key}.station", case)
    for name, gear in cfg["gears"].items():
        _check_gear(name, gear, case)
    for name, mesh in cfg["meshes"].items():
        found += _check_mesh(cfg, name, mesh, Path(base_dir), case)
    flanks = {name: mesh["flank"] for name, mesh in cfg["meshes"].items()}
    first = next(iter(flanks))
    for name, flank in flanks.items():
        if flank != flanks[first]:
            raise ConfigError(f"meshes.{name}.flank", flank,
                              f"differs from meshes.{first}.flank ({flanks[first]!r}): set "
                              f"meshes.{name}.flank: {flanks[first]}; the flank "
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
            first = names.index(block["name"])
            raise ConfigError(f"{path}.name", block["name"],
                              f"speed block names must be unique: block {first} has it; rename "
                              f"this block (e.g. '{block['name']}_{i}')", case)
        has_range = all(k in block for k in ("start", "stop", "num"))
        if has_range == ("values" in block):
            raise ConfigError(path, block, "give either start, stop and num (rpm, rpm, count), "
                              "or values (a list of rpm)", case)
        if has_range and block["stop"] < block["start"]:
            raise ConfigError(f"{path}.stop", block["stop"],
                              f"must not be below start ({block['start']:g} rpm): swap start "
                              "and stop (rpm)", case)
        if has_range and block["num"] == 1 and block["stop"] != block["start"]:
            raise ConfigError(f"{path}.num", 1,
                              f"one speed between start {block['start']:g} rpm and stop "
                              f"{block['stop']:g} rpm is ambiguous: give num ≥ 2 (rpm step "
                              "(stop − start)/(num − 1)), or stop = start for one speed", case)
        if "values" in block:
            values = [float(v) for v in block["values"]]
            for j in range(1, len(values)):
                if values[j] in values[:j]:
                    raise ConfigError(f"{path}.values[{j}]", values[j],
                                      "listed twice in the block (rpm): delete it", case)
    found += _check_speed_overlaps(cfg, case)
    _check_report(cfg, case)
    _check_ste_settings(cfg, Path(base_dir), case)
    check_supports(cfg, case)
    return found


def _check_bearing_stations(cfg: Mapping, case: str | None) -> list[ConfigWarning]:
    """Two ground bearings at one station of a shaft (refused); a ground bearing within half
    the face width of a gear's station (a warning; module docstring)."""
    seen: dict[tuple[str, float], str] = {}
    found = []
    for name, bearing in cfg["bearings"].items():
        if "to" in bearing:
            continue
        where = (bearing["shaft"], round(float(bearing["station"]), 9))
        if where in seen:
            raise ConfigError(
                f"bearings.{name}.station", bearing["station"],
                f"bearing '{seen[where]}' is already at station {bearing['station']:g} m of "
                f"shaft '{bearing['shaft']}': two bearings at one node are one spring of the "
                f"summed stiffness; give one bearing with the summed stiffness (N/m, N·m/rad) "
                f"or move bearings.{name}.station to the bearing's own station (m)", case)
        seen[where] = name
        for gear_name, gear in cfg["gears"].items():
            half = 0.5 * gear["face_width"]
            gap = abs(float(bearing["station"]) - float(gear["station"]))
            if gear["shaft"] == bearing["shaft"] and gap < half:
                found.append(ConfigWarning(
                    f"bearings.{name}.station", bearing["station"],
                    f"within the face of gear '{gear_name}' (station {gear['station']:g} m, "
                    f"face width {gear['face_width']:g} m): the mesh force goes straight into "
                    f"the bearing, as for an idler on a fixed pin; for a bearing beside the "
                    f"gear give a station outside {gear['station'] - half:g}–"
                    f"{gear['station'] + half:g} m", case))
    return found


def _check_speed_overlaps(cfg: Mapping, case: str | None) -> list[ConfigWarning]:
    """Speed blocks whose ranges overlap: a warning naming the later block."""
    blocks = [speed_block(b) for b in cfg["operating"]["speeds_rpm"]]
    found = []
    for i, block in enumerate(blocks):
        lo, hi = min(block.speeds_rpm), max(block.speeds_rpm)
        for other in blocks[:i]:
            o_lo, o_hi = min(other.speeds_rpm), max(other.speeds_rpm)
            if lo <= o_hi and o_lo <= hi:
                found.append(ConfigWarning(
                    f"operating.speeds_rpm[{i}]", block.name,
                    f"overlaps block '{other.name}' ({o_lo:g}–{o_hi:g} rpm) with "
                    f"{lo:g}–{hi:g} rpm: the shared speeds are computed twice; start this "
                    f"block above {o_hi:g} rpm or end it below {o_lo:g} rpm", case))
                break
    return found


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



def _other_meshes(cfg, gear: str, name: str) -> list[str]:
    return [m for m, mesh in cfg["meshes"].items()
            if m != name and gear in (mesh["driver"], mesh["driven"])]


def _check_mesh(cfg, name: str, mesh: Mapping, base_dir: Path,
                case: str | None) -> list[ConfigWarning]:
    path = f"meshes.{name}"
    for role in ("driver", "driven"):
        _check_ref(cfg, "gears", mesh[role], f"{path}.{role}", case)
    if mesh["driver"] == mesh["driven"]:
        mates = [g for g in cfg["gears"] if g != mesh["driver"]
                 and cfg["gears"][g]["kind"] == cfg["gears"][mesh["driver"]]["kind"]]
        raise ConfigError(f"{path}.driven", mesh["driven"],
                          f"a gear cannot mesh with itself: name its mate (gears of kind "
                          f"{cfg['gears'][mesh['driver']]['kind']}: {mates})", case)
    g1, g2 = cfg["gears"][mesh["driver"]], cfg["gears"][mesh["driven"]]
    if g1["shaft"] == g2["shaft"]:
        raise ConfigError(f"{path}.driven", mesh["driven"],
                          f"both gears are on shaft '{g1['shaft']}'", case)
    if g1["kind"] != g2["kind"]:
        # blame the gear that also meshes elsewhere less: the one whose kind is the odd one
        # blame the reference to a gear that meshes elsewhere (a name taken from another mesh)
        role, gear = ("driven", g2)
        if _other_meshes(cfg, mesh["driver"], name) and not _other_meshes(cfg, mesh["driven"],
                                                                          name):
            role, gear = ("driver", g1)
        other = g1 if role == "driven" else g2
        elsewhere = _other_meshes(cfg, mesh[role], name)
        also = f" (it is also in mesh(es) {elsewhere})" if elsewhere else ""
        mates = [g for g, e in cfg["gears"].items() if e["kind"] == other["kind"]
                 and g != mesh["driver" if role == "driven" else "driven"]]
        raise ConfigError(f"{path}.{role}", mesh[role],
                          f"a {gear['kind']} gear{also} cannot mesh with a {other['kind']} "
                          f"gear; gears of kind {other['kind']}: {mates}", case)
    if not math.isclose(g1["module"], g2["module"], rel_tol=1e-9):
        _module_mismatch(cfg, name, mesh, g1, g2, case)
    if not math.isclose(g1["pressure_angle_deg"], g2["pressure_angle_deg"], rel_tol=1e-9):
        raise ConfigError(f"gears.{mesh['driven']}.pressure_angle_deg", g2["pressure_angle_deg"],
                          f"differs from its mate '{mesh['driver']}' "
                          f"({g1['pressure_angle_deg']} deg) in mesh '{name}': mating gears "
                          f"need one normal pressure angle (deg)", case)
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
    found = _check_pair_geometry(cfg, name, mesh, case)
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
    return found


def _centre_distance_from_shafts(cfg, g1, g2) -> float:
    """Distance [m] between the axes of two parallel shafts, at the gears' stations."""
    a1 = unit_vector(cfg["shafts"][g1["shaft"]]["axis"], "axis")
    offset = (station_position(cfg, g2["shaft"], g2["station"])
              - station_position(cfg, g1["shaft"], g1["station"]))
    return float(np.linalg.norm(offset - (offset @ a1) * a1))


def _tight_centre_distance(g1, g2, module: float) -> float:
    return geometry.operating_centre_distance(
        g1["teeth"], g2["teeth"], module, g1["profile_shift"], g2["profile_shift"],
        math.radians(g1["pressure_angle_deg"]), math.radians(g1["helix_angle_deg"]))


def _module_mismatch(cfg, name, mesh, g1, g2, case) -> None:
    """Two modules in one mesh: blame the gear whose module does not fit the centre distance
    the shafts set (cylindrical; for a bevel pair, the driven gear), and say which fits."""
    roles = ((mesh["driver"], g1, g2), (mesh["driven"], g2, g1))
    blamed, gear, mate = roles[1]
    fit = None
    if g1["kind"] != "spiral_bevel" and _parallel(cfg, g1, g2):
        distance = _centre_distance_from_shafts(cfg, g1, g2)
        # a_w is proportional to the module at given teeth, shifts and angles
        fit = distance / _tight_centre_distance(g1, g2, 1.0)
        if abs(math.log(g1["module"] / fit)) > abs(math.log(g2["module"] / fit)):
            blamed, gear, mate = roles[0]
    fits = (f"; the centre distance {distance:.6g} m of the shafts fits module {fit:.6g} m: "
            f"set gears.{blamed}.module: {mate['module']:g}" if fit is not None else
            f": set gears.{blamed}.module: {mate['module']:g} (m)")
    other = mesh["driven"] if blamed == mesh["driver"] else mesh["driver"]
    raise ConfigError(f"gears.{blamed}.module", gear["module"],
                      f"differs from its mate '{other}' ({mate['module']:g} m) in mesh "
                      f"'{name}'{fits}", case)


def _tip_radius(gear: Mapping) -> float:
    """Tip radius [m] of a cylindrical gear, r_a = m_n (z / (2 cos β) + h_a* + x) (ISO 21771,
    no tip shortening)."""
    beta = math.radians(gear["helix_angle_deg"])
    return gear["module"] * (gear["teeth"] / (2 * math.cos(beta)) + gear["addendum_coefficient"]
                             + gear["profile_shift"])


def _piece(cfg, name: str, mesh: Mapping, case: str | None) -> dict:
    """The ste slice of a mesh as :func:`pipeline.study.pair.analytic_pair` reads it (the keys
    of :func:`pipeline.study.slices.ste_slice`, helix sense or shaft angle included)."""
    piece = {"mesh": name, "mesh_config": mesh,
             "gears": {role: cfg["gears"][mesh[role]] for role in ("driver", "driven")},
             "materials": {role: cfg["materials"][cfg["gears"][mesh[role]]["material"]]
                           for role in ("driver", "driven")}}
    if mesh_is_bevel(cfg, mesh):
        piece["shaft_angle_deg"] = math.degrees(
            bevel_shaft_angle(cfg, cfg["gears"][mesh["driver"]], cfg["gears"][mesh["driven"]]))
    else:
        piece["helix_sense"] = helix_sense(cfg, mesh, case)
    return piece


def _check_pair_geometry(cfg, name: str, mesh: Mapping,
                         case: str | None) -> list[ConfigWarning]:
    """The tooth geometry of every pair, whatever its excitation method: tip/root clearance,
    involute and tip/fillet interference, undercut in the active profile and a contact ratio
    below 1 (:func:`pipeline.gears.mesh_geometry.cylindrical_pair_geometry`, on the virtual
    cylindrical pair for a bevel mesh). A gear undercut below its active profile is a
    warning."""
    pair, _ = analytic_pair(_piece(cfg, name, dict(mesh, excitation={}), case))
    bevel = pair.kind == "spiral_bevel"
    names = (mesh["driver"], mesh["driven"])
    try:
        spec = virtual_cylindrical_pair(pair).spec if bevel else pair
        geom = _pair_geometry(spec)
    except (GearGeometryError, ValueError) as exc:
        if not bevel and isinstance(exc, InterferenceError | UndercutError | ContactRatioError):
            _blame_pair_geometry(name, names, spec, exc, case)
        raise ConfigError(f"gears.{names[0]}", names[0], f"mesh '{name}': {exc}",
                          case) from None
    found = []
    for gear_name, profile in zip(names, (geom.pinion, geom.wheel), strict=True):
        if profile.undercut and not bevel:
            found.append(ConfigWarning(
                f"gears.{gear_name}.profile_shift", cfg["gears"][gear_name]["profile_shift"],
                f"mesh '{name}': the generating rack undercuts the tooth root (form diameter "
                f"{2 * profile.form_radius:.6g} m); the contact stays above it, so the model "
                "holds, but the root is weakened", case))
    return found


@functools.lru_cache(maxsize=64)
def _pair_geometry(spec):
    """:func:`cylindrical_pair_geometry`, once per pair (the cases of a study share gears)."""
    return cylindrical_pair_geometry(spec)


def _rack_undercut_limits(spec, i: int) -> tuple[float, int]:
    """Profile shift x_min [1] and tooth count z_min free of undercut for gear ``i`` of a
    cylindrical pair: x_min = h* − z sin²α_t / (2 cos β), z_min = 2 (h* − x) cos β / sin²α_t,
    h* = h_fP* − ρ_fP* (1 − sin α_n), the straight flank of the generating rack (ISO 21771)."""
    alpha_t = geometry.transverse_pressure_angle(spec.normal_pressure_angle, spec.helix_angle)
    h = (spec.dedendum_coefficient[i]
         - spec.tip_radius_coefficient[i] * (1 - math.sin(spec.normal_pressure_angle)))
    sin2, cos_b = math.sin(alpha_t) ** 2, math.cos(spec.helix_angle)
    x_min = h - spec.teeth[i] * sin2 / (2 * cos_b)
    z_min = math.ceil(2 * (h - spec.profile_shift[i]) * cos_b / sin2 - 1e-9)
    return x_min, z_min


def _first_fit(spec, field: str, i: int, start: float, step: float,
               compensate: bool = False) -> float | None:
    """The first value start + k·step (k = 0 … 200) of ``field`` of gear ``i`` for which the
    pair's geometry passes every check of :func:`cylindrical_pair_geometry` (``compensate``:
    the mate's value moves the other way, x1 + x2 kept, so the centre distance stays)."""
    for k in range(201):
        values = list(getattr(spec, field))
        value = round(start + k * step, 6)
        if compensate:
            values[1 - i] = round(values[1 - i] - (value - values[i]), 6)
        values[i] = value
        try:
            cylindrical_pair_geometry(replace(spec, **{field: tuple(values)}))
        except GearGeometryError:
            continue
        return value
    return None


def _profiles(spec):
    return tuple(tooth_profile(spec.teeth[i], spec.normal_module, spec.normal_pressure_angle,
                               spec.helix_angle, spec.profile_shift[i],
                               spec.addendum_coefficient[i], spec.dedendum_coefficient[i],
                               spec.tip_radius_coefficient[i]) for i in (0, 1))


def _blame_pair_geometry(mesh: str, names, spec, exc, case) -> None:
    """The gear key behind a geometry error of a cylindrical pair, and the value that fits."""
    m = spec.normal_module
    p = _profiles(spec)
    a_w = geometry.operating_centre_distance(spec.teeth[0], spec.teeth[1], m,
                                             *spec.profile_shift, spec.normal_pressure_angle,
                                             spec.helix_angle)
    rb = (p[0].base_radius, p[1].base_radius)
    loa = a_w * math.sin(math.acos((rb[0] + rb[1]) / a_w))
    h_a = spec.addendum_coefficient
    text = str(exc)
    if isinstance(exc, ContactRatioError):
        i = 0 if h_a[0] <= h_a[1] else 1
        fit = _first_fit(spec, "addendum_coefficient", i, h_a[i] + 0.01, 0.01)
        wider = ""
        if spec.helix_angle > 0:
            eps_a = _contact_ratio(spec, p, a_w, loa)
            b_min = (1 - eps_a) * math.pi * m / math.sin(spec.helix_angle)
            wider = f", or widen face_width to ≥ {b_min:.4g} m (ε_β = b sin β / (π m_n))"
        fix = (f"set gears.{names[i]}.addendum_coefficient: {fit:g} (in modules; 1.0 is the "
               f"standard addendum){wider}" if fit is not None else
               f"give more teeth or longer addenda{wider}")
        raise ConfigError(f"gears.{names[i]}.addendum_coefficient", h_a[i],
                          f"mesh '{mesh}': {text}: the teeth are too short to keep "
                          f"a pair always in contact (ε_α = g_α / p_bt, ISO 21771); {fix}",
                          case)
    if "clearance" in text:
        c = [a_w - p[i].tip_radius - p[1 - i].root_radius for i in (0, 1)]
        i = int(np.argmin(c))
        fit = _fit_or_bound(spec, i, math.floor((h_a[i] + c[i] / m) * 1000) / 1000)
        raise ConfigError(
            f"gears.{names[i]}.addendum_coefficient", h_a[i],
            f"mesh '{mesh}': the tip of '{names[i]}' (r_a = {p[i].tip_radius:.6g} m) reaches "
            f"below the root circle of '{names[1 - i]}' (r_f = {p[1 - i].root_radius:.6g} m): "
            f"tip-to-root clearance a_w − r_a − r_f = {c[i]:.3g} m < 0; set "
            f"gears.{names[i]}.addendum_coefficient ≤ {fit:g} (in modules), or raise "
            f"gears.{names[1 - i]}.dedendum_coefficient", case)
    if "interference point" in text:
        i = 1 if text.startswith("wheel tip") else 0     # the gear whose tip goes too far
        victim = 1 - i
        if isinstance(exc, UndercutError):
            _blame_undercut(mesh, names, spec, victim, text, case)
        r_max = math.hypot(rb[i], loa)
        fit = _fit_or_bound(spec, i,
                            math.floor((h_a[i] - (p[i].tip_radius - r_max) / m) * 1000) / 1000)
        raise ConfigError(
            f"gears.{names[i]}.addendum_coefficient", h_a[i],
            f"mesh '{mesh}': {text}: the tip of '{names[i]}' (r_a = {p[i].tip_radius:.6g} m) "
            f"must stay within √(r_b² + (a_w sin α_wt)²) = {r_max:.6g} m; set "
            f"gears.{names[i]}.addendum_coefficient ≤ {fit:g} (in modules), or raise "
            f"gears.{names[victim]}.profile_shift", case)
    victim = 0 if text.startswith("pinion") else 1
    if isinstance(exc, UndercutError):
        _blame_undercut(mesh, names, spec, victim, text, case)
    i = 1 - victim
    roll_form = math.sqrt(max(p[victim].form_radius ** 2 - rb[victim] ** 2, 0.0))
    r_max = math.hypot(rb[i], loa - roll_form)
    fit = _fit_or_bound(spec, i, math.floor((h_a[i] - (p[i].tip_radius - r_max) / m) * 1000)
                        / 1000)
    raise ConfigError(
        f"gears.{names[i]}.addendum_coefficient", h_a[i],
        f"mesh '{mesh}': {text}: the tip of '{names[i]}' must stay within {r_max:.6g} m to "
        f"meet '{names[victim]}' above its form diameter; set "
        f"gears.{names[i]}.addendum_coefficient ≤ {fit:g} (in modules), or raise "
        f"gears.{names[victim]}.profile_shift", case)


def _fit_or_bound(spec, i: int, bound: float) -> float:
    """The largest addendum coefficient of gear ``i`` at or below ``bound`` (a closed-form
    limit of one condition) for which the whole pair geometry passes, in steps of 0.005;
    ``bound`` itself when none does within 1 module."""
    fit = _first_fit(spec, "addendum_coefficient", i, bound, -0.005)
    return bound if fit is None or fit < bound - 1.0 else fit


def _blame_undercut(mesh, names, spec, i, text, case) -> None:
    x_min, z_min = _rack_undercut_limits(spec, i)
    fit = _first_fit(spec, "profile_shift", i, math.ceil(x_min * 100) / 100, 0.01,
                     compensate=True)
    x_fit = fit if fit is not None else math.ceil(x_min * 100) / 100
    raise ConfigError(
        f"gears.{names[i]}.profile_shift", spec.profile_shift[i],
        f"mesh '{mesh}': {text}: '{names[i]}' has too few teeth ({spec.teeth[i]:g}) for its "
        f"profile shift at α_n = {math.degrees(spec.normal_pressure_angle):g} deg (no undercut "
        f"needs z ≥ 2 (h* − x) cos β / sin²α_t = {z_min}); set "
        f"gears.{names[i]}.profile_shift ≥ {x_fit:g} (in modules; x_min = "
        f"{x_min:.3g} for no undercut; the mate's profile_shift lowered by as much keeps the "
        "centre distance), or give more teeth", case)


def _contact_ratio(spec, p, a_w, loa) -> float:
    """ε_α = (√(r_a1² − r_b1²) + √(r_a2² − r_b2²) − a_w sin α_wt) / p_bt (ISO 21771)."""
    g_alpha = sum(math.sqrt(max(q.tip_radius ** 2 - q.base_radius ** 2, 0.0)) for q in p) - loa
    return g_alpha / (2 * math.pi * p[0].base_radius / spec.teeth[0])


def _parallel(cfg, g1, g2) -> bool:
    a1 = unit_vector(cfg["shafts"][g1["shaft"]]["axis"], "axis")
    a2 = unit_vector(cfg["shafts"][g2["shaft"]]["axis"], "axis")
    return bool(np.linalg.norm(np.cross(a1, a2)) <= 1e-6)


def _check_cylindrical_placement(cfg, name, g1, g2, mesh, case) -> None:
    a1 = unit_vector(cfg["shafts"][g1["shaft"]]["axis"], "axis")
    a2 = unit_vector(cfg["shafts"][g2["shaft"]]["axis"], "axis")
    if np.linalg.norm(np.cross(a1, a2)) > 1e-6:
        angle = math.degrees(math.acos(min(1.0, abs(float(a1 @ a2)))))
        # blame the axis off the housing frame's directions (the other one likely is right)
        wrong, right, ref = g2["shaft"], g1["shaft"], a1
        if np.max(np.abs(a1)) < 1 - 1e-9 <= np.max(np.abs(a2)):
            wrong, right, ref = g1["shaft"], g2["shaft"], a2
        fit = [float(f"{v:.6g}") for v in (ref if a1 @ a2 >= 0 else -ref)]
        raise ConfigError(f"shafts.{wrong}.axis", cfg["shafts"][wrong]["axis"],
                          f"{g1['kind']} mesh '{name}' needs parallel shaft axes, but the axes "
                          f"of shafts '{g1['shaft']}' and '{g2['shaft']}' cross at "
                          f"{angle:.4g} deg: set shafts.{wrong}.axis: {fit} (parallel to shaft "
                          f"'{right}'; crossed axes need a spiral_bevel pair)", case)
    c1 = station_position(cfg, g1["shaft"], g1["station"])
    c2 = station_position(cfg, g2["shaft"], g2["station"])
    offset = c2 - c1
    axial = float(offset @ a1)
    radial = offset - axial * a1
    distance = float(np.linalg.norm(radial))
    expected = _tight_centre_distance(g1, g2, g1["module"])
    tolerance = max(1e-5, 1e-4 * expected)
    if abs(distance - expected) > tolerance:
        shaft = g2["shaft"]
        origin = np.asarray(cfg["shafts"][shaft]["origin"], float)
        direction = radial / distance if distance > 0 else local_frame(a1)[1]
        moved = [float(f"{v:.6g}") for v in origin + (expected - distance) * direction]
        tips = sum(_tip_radius(g) for g in (g1, g2))
        if distance > tips:
            what = (f"too far apart: the tip circles (r_a1 + r_a2 = {tips:.6g} m) do not reach "
                    "each other, the gears do not mesh")
        elif distance > expected:
            what = "too far apart: the gears mesh with backlash the model does not hold"
        else:
            what = "too close: the flanks would interpenetrate"
        raise ConfigError(
            f"shafts.{shaft}.origin", cfg["shafts"][shaft]["origin"],
            f"mesh '{name}': the centre distance set by shafts.{g1['shaft']}.origin and "
            f"shafts.{shaft}.origin is {distance:.6g} m but the gears need {expected:.6g} m "
            f"(a_w from m_n, z1 + z2, β and the profile shifts, ISO 21771; tolerance "
            f"{tolerance:.2g} m), {what}: move shafts.{shaft}.origin to {moved} (m), or change "
            f"the gears' teeth, module or profile_shift", case,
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
            width = min(cfg["gears"][mesh[r]]["face_width"] for r in ("driver", "driven"))
            raise ConfigError(f"{path}.mean_stiffness", None,
                              f"method synthetic needs mean_stiffness (N/m), e.g. c_γ b ≈ "
                              f"2e10 N/m² × {width:g} m = {2e10 * width:.3g} N/m (ISO 6336-1 "
                              "method C, c_γ ≈ 20 N/(mm·µm))", case)
        orders = [h["order"] for h in excitation["harmonics"]]
        if len(set(orders)) != len(orders):
            twice = sorted({o for o in orders if orders.count(o) > 1})
            raise ConfigError(f"{path}.harmonics", orders,
                              f"each order may appear once, order(s) {twice} appear more: give "
                              "one entry per order (amplitude relative to mean_stiffness, "
                              "phase_deg in deg)", case)
        total = sum(h["amplitude"] for h in excitation["harmonics"])
        if total >= 1.0:
            raise ConfigError(f"{path}.harmonics", excitation["harmonics"],
                              f"relative amplitudes sum to {total:.3g} ≥ 1: the stiffness could "
                              f"become zero or negative; scale them by {0.95 / total:.3g} (sum "
                              "0.95) or less", case)
    elif method == "table":
        if "file" not in excitation:
            raise ConfigError(f"{path}.file", None,
                              "method table needs a file: the CSV of the STE (columns "
                              f"{', '.join(ste_table.COLUMNS)}), its path relative to the study "
                              "folder", case)
    else:
        for role in ("driver", "driven"):
            micro = excitation.get("modifications", {}).get(role)
            errors = micro["pitch_errors"] if micro is not None else []
            teeth = cfg["gears"][mesh[role]]["teeth"]
            if errors and len(errors) != teeth:
                raise ConfigError(f"{path}.modifications.{role}.pitch_errors", errors,
                                  f"needs one value per tooth of gear '{mesh[role]}' ({teeth} "
                                  f"values, m), got {len(errors)}", case)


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
                                  f"than {2 * top}): set ste.points_per_period: "
                                  f"{max(8, 2 ** (2 * top).bit_length())}", case)
        elif excitation["method"] == "analytic":
            _check_analytic(cfg, name, mesh, ratios[name], step, case)
        elif excitation["method"] == "table":
            file_path = resolve_path(excitation["file"], base_dir)
            key = f"meshes.{name}.excitation.file"
            folder = Path(base_dir).resolve()
            if not Path(file_path).resolve().is_relative_to(folder):
                raise ConfigError(
                    key, excitation["file"],
                    f"resolves to {Path(file_path).resolve()}, outside the study folder "
                    f"{folder}: the results would depend on a file the study does not hold "
                    f"(nor its provenance); copy it into the study folder and give its path "
                    f"relative to it, e.g. '{Path(file_path).name}'", case)
            driver = cfg["gears"][mesh["driver"]]
            spec = table_excitation(excitation)
            try:
                table = ste_table.read_ste_table(file_path, driver["teeth"], spec.angle_span,
                                                 spec.interpolation)
            except ste_table.TableError as exc:
                raise ConfigError(key, excitation["file"], f"{Path(file_path).name}: {exc}",
                                  case) from exc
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
    piece = _piece(cfg, name, mesh, case)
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

    A shaft on which no bearing or coupling sits is refused by name. Otherwise the count of
    zero-energy modes of the stiffness matrix is checked against the kinematic spin modes the
    supports allow (:func:`pipeline.fem.static.rigid_modes`); it does not depend on the value
    of a positive mesh stiffness, so a nominal k̄ stands in for the stiffness stage's. An
    extra mode is traced to the shafts and directions it moves (:func:`free_directions`), so
    the message says which bearing stiffness to add.

    Raises
    ------
    ConfigError
        Naming the bearings key, the shaft, the free direction(s) and the fix.
    """
    for shaft in config["shafts"]:
        held = [n for kind in ("bearings", "couplings") for n, e in config[kind].items()
                if shaft in (e["shaft"], e.get("to", {}).get("shaft"))]
        if not held:
            middle = 0.5 * shaft_length(config["shafts"][shaft])
            raise ConfigError(
                "bearings", sorted(config["bearings"]),
                f"shaft '{shaft}' has no bearing (no entry of bearings or couplings on it): it "
                f"is held in no direction; add a bearing on shaft '{shaft}' with radial, axial "
                f"and tilt stiffness (N/m, N/m, N·m/rad), e.g. {{shaft: {shaft}, station: "
                f"{middle:g}, stiffness: {{radial: 3.0e+8, axial: 1.0e+8, tilt: 1.0e+4}}}}, or "
                "two radial bearings and one axial", case)
    nominal = {}
    for name, mesh in config["meshes"].items():
        nominal[name] = mesh["excitation"].get("mean_stiffness", 1.0e9)
    built = build_drive_train(train_spec(config, case), nominal)
    k = assembly.stiffness_matrix(built.model)
    try:
        static.rigid_modes(k, expected=None, dofs=assembly.dof_table(built.model),
                           model=built.model)
    except static.SingularSupportError as exc:
        free = free_directions(static.null_space(k), built.model)
        if not free:
            raise ConfigError("bearings", sorted(config["bearings"]), str(exc), case) from None
        parts = []
        for shaft, directions in free.items():
            own = sorted(n for n, e in config["bearings"].items() if e["shaft"] == shaft)
            radial = [n for n in own
                      if stiffness_block(config["bearings"][n]["stiffness"])[1, 1] > 0]
            if "tilt" in directions and "radial translation" in directions and radial:
                # the radial motion is the tilt about the radial bearing(s)
                directions = [d for d in directions if d != "radial translation"]
                directions[directions.index("tilt")] = f"tilt (about bearing(s) {radial})"
            fixes = " and ".join(_SUPPORT_FIX[d.split(" (")[0]] for d in directions)
            parts.append(f"shaft '{shaft}' is free in {', '.join(directions)}: add a bearing on "
                         f"shaft '{shaft}' with {fixes}, or give one of its bearings {own} "
                         "that stiffness")
        raise ConfigError("bearings", sorted(config["bearings"]),
                          "; ".join(parts) + f" ({exc})", case) from None


#: the bearing stiffness that holds each direction of a shaft (bearings.<name>.stiffness)
_SUPPORT_FIX = {
    "axial translation": "axial stiffness (stiffness.axial, N/m)",
    "radial translation": "radial stiffness (stiffness.radial, N/m)",
    "tilt": "tilt stiffness (stiffness.tilt, N·m/rad) or a second radial bearing at another "
            "station",
}


def free_directions(basis: np.ndarray, model, threshold: float = 1e-4) -> dict[str, list[str]]:
    """The shafts and directions in which the zero-energy modes move (spin excluded).

    A ground spring k e eᵀ on a DoF direction e removes a zero mode exactly when the null
    space has a component along it, Nᵀ e ≠ 0; the participation of a direction of a shaft is
    the largest |Nᵀ e| over its nodes, in the shaft's local frame (x = spin axis). The spin
    is left out: the kinematic rotation of the train is an allowed zero mode.

    Parameters
    ----------
    basis : null space N (n × r) of the stiffness matrix, orthonormal [1]
    model : the drive train (nodes, shafts)
    threshold : participation below threshold × the largest (spin included) is no motion [1]

    Returns
    -------
    shaft name → directions among "axial translation", "radial translation", "tilt", in the
    order of the model's shafts (shafts that do not move are left out)
    """
    blocks = basis.reshape(len(model.nodes), 6, -1)
    parts, top = {}, 0.0
    for s in model.shafts:
        r = local_frame(s.axis)
        idx = [i for i, n in enumerate(model.nodes) if n.shaft == s.name]
        if not idx:
            continue
        tr = np.einsum("ij,njr->nir", r, blocks[idx, :3])   # (nodes, local direction, modes)
        ro = np.einsum("ij,njr->nir", r, blocks[idx, 3:])
        norm = lambda a: float(np.max(np.linalg.norm(a, axis=-1)))  # noqa: E731
        values = {"axial translation": norm(tr[:, 0]), "radial translation": norm(tr[:, 1:]),
                  "tilt": norm(ro[:, 1:])}
        top = max(top, norm(ro[:, 0]), *values.values())
        parts[s.name] = values
    return {name: [d for d, v in values.items() if v > threshold * top]
            for name, values in parts.items()
            if any(v > threshold * top for v in values.values())}
