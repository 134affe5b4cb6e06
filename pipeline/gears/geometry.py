"""Basic cylindrical and bevel gear geometry (SI: m, rad).

Closed forms from ISO 21771 (cylindrical gears) and ISO 23509 / ISO 10300 (bevel gears, pitch
cone). Every function is pure and vectorises over numpy arrays.
"""

from __future__ import annotations

import numpy as np


def involute(alpha):
    """Involute function inv α = tan α − α.

    Parameters
    ----------
    alpha : float or array, rad
    """
    return np.tan(alpha) - alpha


def inverse_involute(value, tol: float = 1e-14, max_iter: int = 50):
    """Angle α [rad] with inv α = ``value`` (Newton iteration, ISO 21771 eq. for α_wt).

    Parameters
    ----------
    value : float, rad (the involute function value, ≥ 0)
    """
    value = float(value)
    if value < 0:
        raise ValueError(f"involute value must be non-negative, got {value}")
    alpha = np.cbrt(3.0 * value)  # inv α ≈ α³/3 for small α
    for _ in range(max_iter):
        f = np.tan(alpha) - alpha - value
        step = f / np.tan(alpha) ** 2 if alpha > 0 else 0.0
        alpha -= step
        if abs(step) < tol:
            break
    return float(alpha)


def transverse_pressure_angle(normal_pressure_angle, helix_angle):
    """Transverse pressure angle α_t [rad]: tan α_t = tan α_n / cos β (ISO 21771).

    Parameters
    ----------
    normal_pressure_angle : rad
    helix_angle : rad (reference-circle helix angle β; 0 for spur gears)
    """
    return np.arctan(np.tan(normal_pressure_angle) / np.cos(helix_angle))


def base_helix_angle(normal_pressure_angle, helix_angle):
    """Base helix angle β_b [rad]: sin β_b = sin β cos α_n (ISO 21771)."""
    return np.arcsin(np.sin(helix_angle) * np.cos(normal_pressure_angle))


def pitch_radius(teeth, normal_module, helix_angle=0.0):
    """Reference pitch radius r = z m_n / (2 cos β) [m].

    Parameters
    ----------
    teeth : int
    normal_module : m
    helix_angle : rad
    """
    return teeth * normal_module / (2.0 * np.cos(helix_angle))


def base_radius(teeth, normal_module, normal_pressure_angle, helix_angle=0.0):
    """Base radius r_b = r cos α_t [m] (ISO 21771)."""
    alpha_t = transverse_pressure_angle(normal_pressure_angle, helix_angle)
    return pitch_radius(teeth, normal_module, helix_angle) * np.cos(alpha_t)


def operating_transverse_pressure_angle(
    teeth_1, teeth_2, profile_shift_1, profile_shift_2, normal_pressure_angle, helix_angle=0.0
):
    """Operating transverse pressure angle α_wt [rad] of an external pair without backlash.

    inv α_wt = inv α_t + 2 tan α_n (x₁ + x₂) / (z₁ + z₂)   (ISO 21771, eq. for α_wt).
    """
    alpha_t = transverse_pressure_angle(normal_pressure_angle, helix_angle)
    inv_wt = involute(alpha_t) + 2.0 * np.tan(normal_pressure_angle) * (
        profile_shift_1 + profile_shift_2
    ) / (teeth_1 + teeth_2)
    return inverse_involute(inv_wt)


def operating_centre_distance(
    teeth_1, teeth_2, normal_module, profile_shift_1, profile_shift_2,
    normal_pressure_angle, helix_angle=0.0,
):
    """Operating centre distance a_w = (r_b1 + r_b2) / cos α_wt [m] of an external pair."""
    alpha_wt = operating_transverse_pressure_angle(
        teeth_1, teeth_2, profile_shift_1, profile_shift_2, normal_pressure_angle, helix_angle
    )
    rb = base_radius(teeth_1 + teeth_2, normal_module, normal_pressure_angle, helix_angle)
    return float(rb / np.cos(alpha_wt))


def bevel_pitch_angles(teeth_1, teeth_2, shaft_angle):
    """Pitch cone angles (δ₁, δ₂) [rad] of a bevel pair (ISO 23509).

    tan δ₁ = sin Σ / (z₂/z₁ + cos Σ),  δ₂ = Σ − δ₁.

    Parameters
    ----------
    shaft_angle : rad (Σ, 90° for the usual right-angle drive)
    """
    delta_1 = np.arctan2(np.sin(shaft_angle), teeth_2 / teeth_1 + np.cos(shaft_angle))
    return float(delta_1), float(shaft_angle - delta_1)


def bevel_cone_distances(teeth_1, teeth_2, outer_module, face_width, shaft_angle):
    """Outer and mean cone distances (R_e, R_m) [m] of a bevel pair (ISO 23509).

    R_e = r_e1 / sin δ₁ with r_e1 = z₁ m_et / 2, and R_m = R_e − b/2.

    Parameters
    ----------
    outer_module : m (outer transverse module m_et)
    face_width : m
    shaft_angle : rad
    """
    delta_1, _ = bevel_pitch_angles(teeth_1, teeth_2, shaft_angle)
    outer_cone = 0.5 * teeth_1 * outer_module / np.sin(delta_1)
    return float(outer_cone), float(outer_cone - 0.5 * face_width)


def bevel_mean_radii(teeth_1, teeth_2, outer_module, face_width, shaft_angle):
    """Mean pitch radii (rm₁, rm₂) [m] at the mid-face point M: rm_i = R_m sin δ_i (eq. 3)."""
    delta_1, delta_2 = bevel_pitch_angles(teeth_1, teeth_2, shaft_angle)
    _, mean_cone = bevel_cone_distances(teeth_1, teeth_2, outer_module, face_width, shaft_angle)
    return float(mean_cone * np.sin(delta_1)), float(mean_cone * np.sin(delta_2))


def axes_intersection(point_1, axis_1, point_2, axis_2) -> tuple[np.ndarray, float]:
    """Pitch apex of a bevel pair: closest approach of its shaft axes x = p₁ + s a₁ and
    x = p₂ + t a₂ [m].

    With â_i = a_i/|a_i|, w = p₁ − p₂, b = â₁·â₂, d = â₁·w and e = â₂·w, the closest points are
    q₁ = p₁ + s â₁ and q₂ = p₂ + t â₂ with s = (b e − d)/(1 − b²), t = (e − b d)/(1 − b²) (the
    normal equations of min |q₁ − q₂|²). The one apex of the pipeline: the configuration check
    and the drive-train builder (:class:`pipeline.fem.builder.DriveTrainBuilder`) both call it.

    Parameters
    ----------
    point_1, point_2 : a point of each axis [m] (3,)
    axis_1, axis_2 : direction of each axis (3,), any non-zero length

    Returns
    -------
    (apex, gap) : the midpoint (q₁ + q₂)/2 [m] (the apex of intersecting axes) and the miss
    distance |q₁ − q₂| [m] (0 for intersecting axes, the offset of a hypoid-like pair otherwise)

    Raises
    ------
    ValueError for a zero axis or parallel axes (|â₁ × â₂| < 1e-9: no single closest point).
    """
    p1, p2 = np.asarray(point_1, dtype=float), np.asarray(point_2, dtype=float)
    a1, a2 = np.asarray(axis_1, dtype=float), np.asarray(axis_2, dtype=float)
    n1, n2 = np.linalg.norm(a1), np.linalg.norm(a2)
    if not (n1 > 0 and n2 > 0):
        raise ValueError("a shaft axis must not be the zero vector")
    a1, a2 = a1 / n1, a2 / n2
    if np.linalg.norm(np.cross(a1, a2)) < 1e-9:
        raise ValueError("bevel shaft axes are parallel: they have no single closest point")
    w = p1 - p2
    b = float(a1 @ a2)
    d, e = float(a1 @ w), float(a2 @ w)
    denom = 1.0 - b * b
    s = (b * e - d) / denom
    t = (e - b * d) / denom
    q1, q2 = p1 + s * a1, p2 + t * a2
    return 0.5 * (q1 + q2), float(np.linalg.norm(q1 - q2))
