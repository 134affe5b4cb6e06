"""Mesh-coupling vector D of a gear pair (docs/mesh-vector.md §1, §2, §3, §4).

With P the mesh point (pitch point for cylindrical gears, mean point for bevel gears),
r_i = P − c_i from the gear node c_i, and w the direction of the force that gear 1 (driver)
applies on gear 2, scaled so that its component along the STE measuring direction is 1:

    δ = D q,   D = [wᵀ, (r₁ × w)ᵀ, −wᵀ, −(r₂ × w)ᵀ]   (1×12, DoFs u, v, w, θX, θY, θZ of
    node 1 then node 2, housing frame),   K_ms = k DᵀD.

δ > 0 is an approach (compression) along the contacting flank. The mesh force on gear 2 is
k δ w (on gear 1 it is −k δ w), k being the stiffness along the STE direction (eq. 4 with
r_b1, eq. 6 with rm₁). Because n·(θ × r) = θ·(r × n), D annihilates every rigid motion of the
pair (Velex & Maatar 1996, JSV 191(5); Kahraman 1994, J. Mech. Des. 116; Cheng & Lim 2001,
JSV 240(3)).

Cylindrical (external spur/helical): e_c = unit transverse component of c₂ − c₁, e_t = a₁ × e_c,
w = σ cos α_wt e_t + sin α_wt e_c + h tan β_b a₁ (tan β_b = tan β cos α_t), σ = ±1 the sense of
the tangential force on gear 2 (drive sense × flank), h = −σ·hand (hand = +1 right-handed
driver). The sign of h follows from n ⊥ tooth line on the pitch cylinder (a right-hand helix
advances along +a as it turns positively about a). ISO 21771 for the angles.

Spiral bevel: axes a_i point from the apex towards the gear bodies, Σ = ∠(a₁, a₂),
tan δ₁ = sin Σ / (z₂/z₁ + cos Σ), g = cos δ₁ a₁ + sin δ₁ e_r1 (pitch generator), P = apex + R_m g,
e_t1 = a₁ × e_r1, m₁ = cos δ₁ e_r1 − sin δ₁ a₁ (outward normal of the pinion pitch cone),

    n = σ cos α_n cos β_m e_t1 + sin α_n m₁ + s cos α_n sin β_m g,   w = n / (cos α_n cos β_m),

with s = ±1 the thrust case: s = +1 gives the pinion thrust
W_a1 = (W_t / cos β_m)(tan α_n sin δ₁ − sin β_m cos δ₁) and s = −1 the "+" case (away from the
apex), which are the Gleason / ISO 10300 / AGMA 2005 formulas; radial
W_r1 = (W_t / cos β_m)(tan α_n cos δ₁ ± sin β_m sin δ₁). :func:`bevel_thrust_case` derives s
from the spiral hand and the drive sense (n ⊥ tooth line on the pitch cone).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from pipeline.gears.geometry import bevel_pitch_angles

from .frames import unit


@dataclass(frozen=True, eq=False)
class MeshGeometry:
    """Geometry of one mesh and its force split per unit normal load.

    Attributes
    ----------
    vector : D (12,) [1, m]
    point : mesh point P in the housing frame [m]
    normal : unit normal n (direction of the force of gear 1 on gear 2) [1]
    direction : w = n / (component of n along the STE direction) [1]
    normal_per_load : |w| = normal load per unit load along the STE direction [1]
    lever_1, lever_2 : torsional levers (r_i × w)·a_i: ±r_b for cylindrical, ±rm for bevel [m]
    ratio : kinematic rotation of gear 2 about a₂ per unit rotation of gear 1 about a₁ [1]
        (the rigid kinematic motion with δ = 0; for an external cylindrical pair with parallel
        axes a₂ = a₁, ratio = −R₁/R₂)
    tangential_1, radial_1, axial_1, tangential_2, radial_2, axial_2 : components of the force
        on gear i per unit normal load [1]: tangential = |F·e_ti|, radial = −F·e_ri (positive
        pushes the gear away from its mate), axial = F·a_i (positive along the gear's axis
        vector: for bevel gears, away from the apex, the Gleason sign convention)
    face : unit vector along the face width through P [1]: a₁ (the driver's axis vector) for
        cylindrical gears, the pitch generator g (toe → heel) for bevel gears; the slices of
        :mod:`pipeline.fem.distributed_mesh` lie along it (None for a hand-made geometry)
    axis_1 : unit spin-axis vector a₁ of the driver [1] (the axis of ``lever_1``)
    """

    vector: np.ndarray
    point: np.ndarray
    normal: np.ndarray
    direction: np.ndarray
    normal_per_load: float
    lever_1: float
    lever_2: float
    ratio: float
    tangential_1: float
    radial_1: float
    axial_1: float
    tangential_2: float
    radial_2: float
    axial_2: float
    face: np.ndarray | None = None
    axis_1: np.ndarray | None = None


def mesh_vector_from(
    point: ArrayLike, direction: ArrayLike, center_1: ArrayLike, center_2: ArrayLike
) -> np.ndarray:
    """D = [wᵀ, (r₁×w)ᵀ, −wᵀ, −(r₂×w)ᵀ] (12,) for any mesh (r_i = P − c_i).

    Parameters
    ----------
    point : mesh point P [m]
    direction : w, force direction of gear 1 on gear 2 scaled to the STE direction [1]
    center_1, center_2 : gear nodes c₁, c₂ [m]
    """
    p = np.asarray(point, dtype=float)
    w = np.asarray(direction, dtype=float)
    r1 = p - np.asarray(center_1, dtype=float)
    r2 = p - np.asarray(center_2, dtype=float)
    return np.concatenate([w, np.cross(r1, w), -w, -np.cross(r2, w)])


def _split(force, point, center, axis):
    """(tangential, radial, axial) of a force on a gear (see MeshGeometry)."""
    a = unit(axis)
    r = np.asarray(point) - np.asarray(center)
    r = r - (r @ a) * a
    er = unit(r)
    et = np.cross(a, er)
    return abs(float(force @ et)), float(-(force @ er)), float(force @ a)


def _geometry(p, n, w, c1, c2, a1, a2, ratio, face):
    d = mesh_vector_from(p, w, c1, c2)
    t1, r1, x1 = _split(-n, p, c1, a1)
    t2, r2, x2 = _split(n, p, c2, a2)
    return MeshGeometry(
        vector=d,
        point=p,
        normal=n,
        direction=w,
        normal_per_load=float(np.linalg.norm(w)),
        lever_1=float(d[3:6] @ unit(a1)),
        lever_2=float(d[9:12] @ unit(a2)),
        ratio=float(ratio),
        tangential_1=t1,
        radial_1=r1,
        axial_1=x1,
        tangential_2=t2,
        radial_2=r2,
        axial_2=x2,
        face=unit(face),
        axis_1=unit(a1),
    )


def _sign(value, name) -> int:
    if value not in (1, -1):
        raise ValueError(f"{name} must be +1 or -1, got {value!r}")
    return int(value)


def hand_sign(hand) -> int:
    """+1 for a right-hand helix/spiral, −1 for left-hand, 0 for None/"spur"/"straight"."""
    if hand in (None, "none", "spur", "straight", 0):
        return 0
    mapping = {"right": 1, "left": -1, 1: 1, -1: -1}
    if hand not in mapping:
        raise ValueError(f"hand must be 'right' or 'left', got {hand!r}")
    return mapping[hand]


def flank_sign(flank) -> int:
    """+1 for the drive flank, −1 for the coast flank."""
    mapping = {"drive": 1, "coast": -1}
    if flank not in mapping:
        raise ValueError(f"flank must be 'drive' or 'coast', got {flank!r}")
    return mapping[flank]


def cylindrical_mesh(
    center_1: ArrayLike,
    center_2: ArrayLike,
    axis_1: ArrayLike,
    axis_2: ArrayLike,
    pitch_radius_1: float,
    pitch_radius_2: float,
    transverse_pressure_angle: float,
    base_helix_angle: float = 0.0,
    drive_sense: int = 1,
    flank: str = "drive",
    hand: str | None = None,
    axial_offset: float = 0.0,
    rtol: float = 1e-6,
) -> MeshGeometry:
    """Mesh vector of an external spur/helical pair with parallel axes in any orientation.

    Parameters
    ----------
    center_1, center_2 : gear nodes c₁ (driver), c₂ [m], housing frame
    axis_1, axis_2 : spin-axis vectors of the two shafts (parallel, either sense) [1]
    pitch_radius_1, pitch_radius_2 : operating pitch radii R₁, R₂ [m]; R₁ + R₂ must equal the
        centre distance (transverse distance between the axes) to ``rtol``
    transverse_pressure_angle : operating transverse pressure angle α_wt [rad]
    base_helix_angle : β_b [rad] (0 for spur gears); tan β_b = tan β cos α_t (ISO 21771)
    drive_sense : +1 if the driver rotates positively about ``axis_1``, −1 otherwise
    flank : "drive" (gear 1 drives gear 2) or "coast" (load reversed, other flank in contact)
    hand : helix hand of the driver ("right"/"left"; the wheel has the opposite hand);
        None for spur gears
    axial_offset : axial position of P from c₁ along ``axis_1`` [m] (0: mid-face at the node)

    The STE direction is the transverse line of action: w = σ cos α_wt e_t + sin α_wt e_c
    + h tan β_b a₁ with σ = drive_sense × flank and h = −σ·hand. A rotation θ of the driver
    about σ a₁ gives δ = r_b1 θ, r_b1 = R₁ cos α_wt.
    """
    a1 = unit(axis_1)
    a2 = unit(axis_2)
    if abs(abs(a1 @ a2) - 1.0) > 1e-9:
        raise ValueError("cylindrical gear axes must be parallel")
    c1 = np.asarray(center_1, dtype=float)
    c2 = np.asarray(center_2, dtype=float)
    dc = c2 - c1
    transverse = dc - (dc @ a1) * a1
    distance = float(np.linalg.norm(transverse))
    if distance == 0.0:
        raise ValueError("gear centres lie on the same axis")
    if abs(pitch_radius_1 + pitch_radius_2 - distance) > rtol * distance:
        raise ValueError(
            f"gears do not mesh: R1 + R2 = {pitch_radius_1 + pitch_radius_2} m but the centre "
            f"distance is {distance} m"
        )
    hs = hand_sign(hand)
    if base_helix_angle != 0.0 and hs == 0:
        raise ValueError("a helical mesh needs hand='right' or 'left'")
    sigma = _sign(drive_sense, "drive_sense") * flank_sign(flank)
    h = -sigma * hs
    ec = transverse / distance
    et = np.cross(a1, ec)
    at = transverse_pressure_angle
    w = sigma * np.cos(at) * et + np.sin(at) * ec + h * np.tan(base_helix_angle) * a1
    n = w / np.linalg.norm(w)
    p = c1 + pitch_radius_1 * ec + axial_offset * a1
    ratio = -(pitch_radius_1 / pitch_radius_2) * float(a1 @ a2)
    return _geometry(p, n, w, c1, c2, a1, a2, ratio, a1)


def bevel_thrust_case(hand: str, drive_sense: int = 1, flank: str = "drive") -> int:
    """Thrust case s of :func:`bevel_mesh` from the pinion's spiral hand and rotation.

    s = −σ·hand with σ = drive_sense × flank (drive_sense = +1 when the pinion rotates
    positively about its axis vector, which points from the apex to the back, i.e.
    counter-clockwise seen from the back). So a right-hand pinion turning counter-clockwise
    (seen from the back) or a left-hand one turning clockwise thrusts away from the apex
    (s = −1). Derived, not copied from a table: n ⊥ tooth line on the pitch cone, with the
    AGMA definition of hand (right hand: the outer half of a tooth inclined clockwise from the
    axial plane, seen by an observer looking at the face), so a right-hand tooth advances in
    +e_t1 from toe to heel (checked by the tests). This agrees with the rule as commonly
    quoted from Gleason (left hand clockwise or right hand counter-clockwise, seen from the
    back: thrust away from the apex); confirm against the ISO 10300 / AGMA 2005 table before
    relying on it for a specific design.
    """
    hs = hand_sign(hand)
    if hs == 0:
        raise ValueError("spiral bevel gears need hand='right' or 'left'")
    return -_sign(drive_sense, "drive_sense") * flank_sign(flank) * hs


def bevel_mesh(
    apex: ArrayLike,
    axis_1: ArrayLike,
    axis_2: ArrayLike,
    teeth_1: int,
    teeth_2: int,
    mean_cone_distance: float,
    normal_pressure_angle: float,
    mean_spiral_angle: float,
    thrust: int,
    center_1: ArrayLike,
    center_2: ArrayLike,
    drive_sense: int = 1,
    flank: str = "drive",
) -> MeshGeometry:
    """Mesh vector of a spiral (or straight, β_m = 0) bevel pair with intersecting axes.

    Parameters
    ----------
    apex : common cone apex [m], housing frame
    axis_1, axis_2 : spin-axis vectors of pinion and gear, pointing from the apex towards the
        gear bodies [1] (Σ = angle between them, 0 < Σ < π)
    teeth_1, teeth_2 : z₁, z₂
    mean_cone_distance : R_m [m]
    normal_pressure_angle : α_n [rad]
    mean_spiral_angle : β_m [rad]
    thrust : s = ±1 (see module docstring and :func:`bevel_thrust_case`)
    center_1, center_2 : gear nodes [m] (on the axes for the kinematic relation to hold)
    drive_sense : ±1, sense of the pinion's rotation about ``axis_1``
    flank : "drive" or "coast"; σ = drive_sense × flank sign is the sense of the tangential
        force on the gear (the thrust case s must be given for that flank, see
        :func:`bevel_thrust_case`)

    The STE direction is the tangent at rm₁: a pinion rotation θ about σ a₁ gives δ = rm₁ θ,
    rm₁ = R_m sin δ₁. Straight bevel gears: β_m = 0 (s then has no effect).
    """
    a1 = unit(axis_1)
    a2 = unit(axis_2)
    s = _sign(thrust, "thrust")
    sigma = _sign(drive_sense, "drive_sense") * flank_sign(flank)
    cos_sigma = float(np.clip(a1 @ a2, -1.0, 1.0))
    shaft_angle = float(np.arccos(cos_sigma))
    if not 1e-6 < shaft_angle < np.pi - 1e-6:
        raise ValueError("bevel gear axes must intersect at an angle 0 < Σ < 180°")
    d1, d2 = bevel_pitch_angles(teeth_1, teeth_2, shaft_angle)
    er1 = unit(a2 - cos_sigma * a1)
    et1 = np.cross(a1, er1)
    g = np.cos(d1) * a1 + np.sin(d1) * er1
    m1 = np.cos(d1) * er1 - np.sin(d1) * a1
    an, bm = normal_pressure_angle, mean_spiral_angle
    n = sigma * np.cos(an) * np.cos(bm) * et1 + np.sin(an) * m1 + s * np.cos(an) * np.sin(bm) * g
    w = n / (np.cos(an) * np.cos(bm))
    p = np.asarray(apex, dtype=float) + mean_cone_distance * g
    er2 = unit(g - np.cos(d2) * a2)
    ratio = (np.sin(d1) / np.sin(d2)) * float(et1 @ np.cross(a2, er2))
    return _geometry(p, n, w, np.asarray(center_1, float), np.asarray(center_2, float), a1, a2,
                     ratio, g)
