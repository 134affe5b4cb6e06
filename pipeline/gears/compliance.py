"""Tooth compliance along the path of contact: variable-section cantilever + fillet foundation.

Per unit face width (multiply the stiffness by the face width b, divide the compliance by b).

Beam (potential-energy method, Yang & Lin 1987, J. Mech. Transm. Autom. Des. 109:189; Tian
2004; Chaari et al. 2009, Eur. J. Mech. A/Solids 28:461; with the real trochoidal fillet as
in Ma et al. 2014, Eng. Fail. Anal. 44:179). The tooth is a cantilever along its centre line Y,
half thickness X(Y) from :class:`~pipeline.gears.profile.ToothProfile` (fillet + involute),
clamped at the root circle. A unit normal load at the contact point (X_c, Y_c) makes the angle
α₁ = tan α_c − ψ_b with the normal to the centre line; with A = 2X, I = (2/3) X³ (per unit
width):

    c_b = ∫ [cos α₁ (Y_c − Y) − X_c sin α₁]² / (E′ I) dY
    c_s = ∫ 1.2 cos²α₁ / (G A) dY
    c_a = ∫ sin²α₁ / (E′ A) dY

from Y_f = r_f cos θ_f (root circle) to Y_c.

**Plane strain** is used for the beam terms: E′ = E/(1 − ν²), G = E/(2(1 + ν)), the usual
choice for face widths b ≳ 5 m_n (a wide tooth cannot expand laterally).

Fillet foundation (gear-body) compliance after Sainsot, Velex & Duverger (2004), J. Mech. Des.
126:748–752, with the coefficient table as reproduced in ROSS (petrobras/ross) and the PHM-BGU
library:

    c_f = cos²α₁ / E · [L* (u_f/S_f)² + M* (u_f/S_f) + P* (1 + Q* tan²α₁)]

with X* = A/θ_f² + B h_f² + C h_f/θ_f + D/θ_f + E h_f + F, h_f = r_f/r_int, S_f = 2 r_f θ_f
and u_f = Y_c − X_c tan α₁ − r_f, the distance from the root circle to the point where the
load line crosses the tooth centre line (the definition of Sainsot et al.'s figure; the
BGU code uses the same, ROSS drops the tan term). E is used as published. h_f is clipped to
the fitted range [1.4, 7]; θ_f is not clipped. The formula contains the torsion of the whole
body between the root circle and the clamped bore (its B h_f² terms), so it grows with h_f: a
"solid" body (r_int = 0, shaft size unknown) is taken as clamped at r_int = r_f/2 (h_f = 2, the
assumption of the reference cases of docs/validation.md §5, for which the mean mesh stiffness
agrees with ISO 6336 c_γα·b); give the real bore or shaft diameter where it matters.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .geometry import involute
from .profile import ToothProfile
from .spec import Material

_SAINSOT = {  # A, B, C, D, E, F  (Sainsot, Velex & Duverger 2004, Table)
    "L": (-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045),
    "M": (60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086),
    "P": (-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236),
    "Q": (-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904),
}
HF_RANGE = (1.4, 7.0)
HF_SOLID = 2.0
_GL_X, _GL_W = np.polynomial.legendre.leggauss(40)


@dataclass(frozen=True)
class ToothCompliance:
    """Compliances per unit face width [m²/N] of one tooth at given contacts.

    Attributes: bending, shear, axial, foundation (arrays like the roll lengths) and
    ``total`` (their sum); the deflection of a tooth of width b under a load F is F·c/b.
    Also the contact geometry: ``load_angle`` α₁ [rad], ``half_thickness`` X_c [m],
    ``height`` Y_c [m].
    """

    bending: np.ndarray
    shear: np.ndarray
    axial: np.ndarray
    foundation: np.ndarray
    load_angle: np.ndarray
    half_thickness: np.ndarray
    height: np.ndarray

    @property
    def total(self) -> np.ndarray:
        return self.bending + self.shear + self.axial + self.foundation


def contact_point(profile: ToothProfile, roll):
    """Contact point of the tooth at its own roll length ξ [m].

    Returns
    -------
    x_c, y_c : m, half thickness and height along the centre line
    alpha_1 : rad, load angle α₁ = tan α_c − ψ_b (to the normal of the centre line)
    """
    roll = np.asarray(roll, dtype=float)
    rb = profile.base_radius
    r_c = np.hypot(rb, roll)
    alpha_c = np.arctan2(roll, rb)
    psi = profile.base_half_angle - involute(alpha_c)
    return r_c * np.sin(psi), r_c * np.cos(psi), np.tan(alpha_c) - profile.base_half_angle


def sainsot_coefficient(name: str, h_f, theta_f):
    """Sainsot et al. (2004) coefficient X* (name L, M, P or Q) at h_f [1] and θ_f [rad]."""
    a, b, c, d, e, f = _SAINSOT[name]
    return a / theta_f**2 + b * h_f**2 + c * h_f / theta_f + d / theta_f + e * h_f + f


def foundation_compliance(profile: ToothProfile, roll, material: Material,
                          bore_radius: float):
    """Fillet-foundation compliance per unit width [m²/N] (Sainsot et al. 2004).

    Parameters
    ----------
    profile : the tooth
    roll : m, contact roll length ξ on this gear
    material : E is used (as published)
    bore_radius : m, r_int (0 for a solid body → h_f = 2, see module docstring)
    """
    x_c, y_c, a1 = contact_point(profile, roll)
    r_f, theta_f = profile.root_radius, profile.root_half_angle
    h_f = HF_SOLID if bore_radius <= 0 else np.clip(r_f / bore_radius, *HF_RANGE)
    s_f = 2.0 * r_f * theta_f
    u_f = y_c - x_c * np.tan(a1) - r_f
    lam = u_f / s_f
    coef = {k: sainsot_coefficient(k, h_f, theta_f) for k in _SAINSOT}
    return (np.cos(a1) ** 2 / material.youngs_modulus) * (
        coef["L"] * lam**2 + coef["M"] * lam + coef["P"] * (1 + coef["Q"] * np.tan(a1) ** 2))


def beam_compliances(profile: ToothProfile, roll, material: Material):
    """Bending, shear and axial compliances per unit width [m²/N] (plane strain).

    Gauss–Legendre quadrature (40 points) on the fillet part [Y_f, Y_F] and on the involute
    part [Y_F, Y_c] separately (Y_F: form radius), X(Y) interpolated on the profile samples.
    """
    x_c, y_c, a1 = contact_point(profile, roll)
    x_c, y_c, a1 = np.atleast_1d(x_c), np.atleast_1d(y_c), np.atleast_1d(a1)
    e_p = material.youngs_modulus / (1 - material.poisson_ratio**2)
    g = material.youngs_modulus / (2 * (1 + material.poisson_ratio))
    y_tab, x_tab = profile.centreline_coordinates(1200)
    psi_f = profile.half_angle(profile.form_radius)
    y_form = profile.form_radius * np.cos(psi_f)
    y_root = y_tab[0]
    cb = np.zeros_like(y_c)
    cs = np.zeros_like(y_c)
    ca = np.zeros_like(y_c)
    for lo, hi in ((np.full_like(y_c, y_root), np.minimum(y_form, y_c)),
                   (np.minimum(y_form, y_c), y_c)):
        half = 0.5 * (hi - lo)
        y = lo[:, None] + half[:, None] * (_GL_X[None, :] + 1.0)
        w = half[:, None] * _GL_W[None, :]
        x = np.interp(y, y_tab, x_tab)
        area, inertia = 2.0 * x, (2.0 / 3.0) * x**3
        ca1, sa1 = np.cos(a1)[:, None], np.sin(a1)[:, None]
        arm = ca1 * (y_c[:, None] - y) - x_c[:, None] * sa1
        cb += np.sum(w * arm**2 / (e_p * inertia), axis=1)
        cs += np.sum(w * 1.2 * ca1**2 / (g * area), axis=1)
        ca += np.sum(w * sa1**2 / (e_p * area), axis=1)
    return cb, cs, ca


def tooth_compliance(profile: ToothProfile, roll, material: Material,
                     bore_radius: float) -> ToothCompliance:
    """All tooth compliances per unit width at the contact roll lengths ``roll`` [m]."""
    roll = np.atleast_1d(np.asarray(roll, dtype=float))
    cb, cs, ca = beam_compliances(profile, roll, material)
    cf = foundation_compliance(profile, roll, material, bore_radius)
    x_c, y_c, a1 = contact_point(profile, roll)
    return ToothCompliance(bending=cb, shear=cs, axial=ca, foundation=np.atleast_1d(cf),
                           load_angle=a1, half_thickness=x_c, height=y_c)
