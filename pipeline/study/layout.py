"""Where the parts of a case sit and how they turn: stations, axes, bevel apexes, torque flow
and spin senses, read from a validated case configuration (housing frame, SI).

One source for each: the bevel apex and shaft angle (:func:`bevel_apex`,
:func:`bevel_shaft_angle`, from :func:`pipeline.gears.geometry.axes_intersection`), the torque
carried by every shaft (:func:`shaft_torques`) and the sense of rotation of every shaft from
the rolling kinematics (:func:`shaft_spin_senses`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from pipeline.config.errors import ConfigError
from pipeline.gears import geometry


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



def mesh_is_bevel(cfg: Mapping, mesh: Mapping) -> bool:
    """True for a spiral-bevel pair."""
    return cfg["gears"][mesh["driver"]]["kind"] == "spiral_bevel"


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
    senses = {op["input"]["shaft"]: 1 if op["rotation"] == "positive" else -1}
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
    hand = {"right": 1, "left": -1}.get(g1["hand"], 1)
    return int(hand * shaft_spin_senses(cfg, case)[g1["shaft"]])


def mesh_torque_ratios(cfg: Mapping, case: str | None = None) -> dict[str, float]:
    """Driver torque per unit input torque for each mesh, 1."""
    per_unit = shaft_torques(cfg, 1.0, case=case)
    return {name: per_unit[cfg["gears"][mesh["driver"]]["shaft"]]
            for name, mesh in cfg["meshes"].items()}


def mesh_lead_terms(mesh: Mapping) -> list[float]:
    """[C_β,1 + C_β,2, f_Hβ,1 + f_Hβ,2, f_ma] [m] of a mesh distributed over the face width:
    the lead crowning and helix slope of both gears and the misalignment of the analytic
    excitation, or ``meshes.<name>.misalignment`` for the other methods."""
    excitation = mesh.get("excitation", {})
    if excitation.get("method") != "analytic":
        return [0.0, 0.0, float(mesh.get("misalignment", 0.0))]
    # a gear without a modifications block has none (the schema fills the block's keys)
    mods = [excitation.get("modifications", {}).get(r) for r in ("driver", "driven")]
    crown = sum(m["lead_crowning"] for m in mods if m is not None)
    slope = sum(m["helix_slope"] for m in mods if m is not None)
    return [float(crown), float(slope), float(excitation.get("misalignment", 0.0))]
