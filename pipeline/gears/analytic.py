"""Analytic loaded static transmission error (STE) of a gear pair: the public entry point.

:func:`loaded_ste` chains the models of this package:

1. geometry: :mod:`.profile` (rack-generated involute + trochoidal fillet), :mod:`.mesh_geometry`
   (path of contact, contact ratios, error checks); spiral bevel pairs are first replaced by their
   virtual cylindrical pair at the mean point (:mod:`.bevel`);
2. tooth compliance along the path: :mod:`.compliance` (bending, shear, axial, Sainsot
   foundation, plane strain) and :mod:`.contact` (Weber load-dependent line contact);
3. face width: :mod:`.slices` (thin slices staggered by the base helix, coupled);
4. initial separations: :mod:`.modifications` (profile/lead modifications, pitch errors, runout);
5. load sharing: :mod:`.loadsharing` (non-negative pair loads summing to the transmitted load).

The STE is the rigid approach δ along the transverse line of action (eq. 2 of the source
paper, δ = r_b1 θ₁ − r_b2 θ₂, positive when the driven wheel lags), including elastic
deflection and geometric deviations; for spiral bevel pairs it is converted to the tangential
displacement at the mean radius rm₁ (eq. 3).
"""

from __future__ import annotations

import numpy as np

from . import bevel as _bevel
from .compliance import tooth_compliance
from .contact import linear_contact_stiffness, weber_secant_compliance
from .loadsharing import solve_contact
from .mesh_geometry import CylindricalPairGeometry, cylindrical_pair_geometry
from .modifications import (
    ProfileRange,
    cumulative_pitch_deviation,
    lead_removal,
    profile_removal,
    validate_micro,
)
from .slices import coupling_spring, slice_layout, tooth_compliance_blocks
from .spec import GearPairSpec, LoadedSTE, STEOptions

_CHUNK_ENTRIES = 1_500_000  # compliance-matrix entries solved at once (memory bound)


def angle_span(pair: GearPairSpec) -> float:
    """Pinion-angle span [rad] the STE must cover: 2π/z₁, or 2π with pitch errors/runout."""
    return 2 * np.pi if pair.has_errors else 2 * np.pi / pair.teeth[0]


def default_angles(pair: GearPairSpec, per_mesh: int = 256) -> np.ndarray:
    """Pinion angles [rad]: ``per_mesh`` points per mesh period over :func:`angle_span`."""
    n = per_mesh * (int(round(pair.teeth[0])) if pair.has_errors else 1)
    return np.arange(n) * angle_span(pair) / n


def _slice_count(pair: GearPairSpec, options: STEOptions) -> int:
    if pair.kind == "spur" and not pair.has_lead_terms:
        return 1
    return options.slices


def cylindrical_ste(pair: GearPairSpec, geom: CylindricalPairGeometry, torques, angles,
                    options: STEOptions, error_angle_scale: float = 1.0):
    """Core solver for a cylindrical (or virtual cylindrical) pair.

    Parameters
    ----------
    pair : spur/helical spec (for bevel: the virtual pair)
    geom : its :class:`CylindricalPairGeometry`
    torques : (n_T,) N·m, pinion torques (> 0)
    angles : (n_θ,) rad, pinion angles of this (possibly virtual) pair
    options : numerical options
    error_angle_scale : real pinion angle per unit angle of this pair (bevel: 1/cos δ₁)

    Returns
    -------
    dict of arrays: ste (n_T, n_θ), unloaded (n_θ), pair_load (n_T, n_θ, P), pair_index
    (n_θ, P), in_contact, contact_width (n_T, n_θ, P), face_load (n_T, n_θ, S) and
    face_positions (S,) [m]; loads along the transverse LOA [N].
    """
    torques = np.atleast_1d(np.asarray(torques, dtype=float))
    angles = np.atleast_1d(np.asarray(angles, dtype=float))
    if np.any(~(torques > 0)):
        raise ValueError(f"pinion torques must be > 0 N·m (driving pinion), got {torques}")
    z1, z2 = pair.error_teeth or pair.teeth
    p1, p2 = geom.pinion, geom.wheel
    rb1 = p1.base_radius
    loa, p_bt = geom.line_of_action_length, geom.base_pitch
    xi_a, xi_e, xi_i = geom.roll_start, geom.roll_end, geom.roll_pitch
    mats = pair.materials
    bores = (0.5 * pair.bore_diameter[0], 0.5 * pair.bore_diameter[1])
    n_sl = _slice_count(pair, options)
    y, dy = slice_layout(geom.face_width, n_sl)
    tan_bb = np.tan(geom.base_helix_angle)
    spread = 0.5 * geom.face_width * tan_bb
    # -- compliance tables along the path (per unit face width)
    nodes = np.linspace(xi_a, xi_e, options.profile_nodes)
    c1 = tooth_compliance(p1, nodes, mats[0], bores[0])
    c2 = tooth_compliance(p2, loa - nodes, mats[1], bores[1])
    c_tooth = c1.total + c2.total
    # -- candidate pairs (slots) and slice contact positions
    lo = int(np.ceil((xi_i - xi_e - spread) / p_bt)) - 1
    hi = int(np.floor((xi_i + p_bt - xi_a + spread) / p_bt)) + 1
    slots = np.arange(lo, hi + 1)
    u = rb1 * angles
    n_cyc = np.floor(u / p_bt)
    phase = u - n_cyc * p_bt
    pair_index = (n_cyc[:, None] + slots[None, :]).astype(int)
    sweep = pair.helix_sense * y * tan_bb
    xi = xi_i + phase[:, None, None] - slots[None, :, None] * p_bt + sweep[None, None, :]
    # fraction of each slice's contact-line segment inside the path of contact [ξ_A, ξ_E]
    half = 0.5 * dy * tan_bb
    if half > 0:
        inside = np.clip(np.minimum(xi + half, xi_e) - np.maximum(xi - half, xi_a), 0.0, None)
        frac = inside / (2 * half)
        centre = 0.5 * (np.minimum(xi + half, xi_e) + np.maximum(xi - half, xi_a))
        xi = np.where(frac > 0, centre, xi)
    else:
        tol = 1e-12 * p_bt
        frac = ((xi >= xi_a - tol) & (xi <= xi_e + tol)) * 1.0
    allowed = frac > 1e-9
    keep = allowed.any(axis=(0, 2))
    slots, pair_index = slots[keep], pair_index[:, keep]
    xi, allowed, frac = xi[:, keep], allowed[:, keep], frac[:, keep]
    xc = np.clip(xi, xi_a, xi_e)
    # off-path nodes keep a negligible foundation (they only regularise the coupled chain)
    width = np.where(allowed, frac * dy, 1e-6 * dy)
    k_slice = width / np.interp(xc, nodes, c_tooth)
    lam = pair.normal_module if options.coupling_length is None else options.coupling_length
    spring = 0.0 if n_sl == 1 else coupling_spring(float(np.mean(1.0 / c_tooth)), lam, dy)
    c_bend = tooth_compliance_blocks(k_slice, spring)
    # -- initial separations
    ranges, starts = [], []
    for i, (prof, low) in enumerate(((p1, xi_a), (p2, loa - xi_e))):
        form = np.sqrt(max(prof.form_radius**2 - prof.base_radius**2, 0.0))
        tip = np.sqrt(prof.tip_radius**2 - prof.base_radius**2)
        rng = ProfileRange(form=float(form), start=float(low), tip=float(tip))
        ranges.append(rng)
        starts.append(validate_micro(pair.micro[i], prof, rng, geom.face_width,
                                     ("pinion", "wheel")[i]))
    m1, m2 = pair.micro
    sep = (profile_removal(m1, xc, ranges[0], *starts[0])
           + profile_removal(m2, loa - xc, ranges[1], *starts[1])
           + (lead_removal(m1, y, geom.face_width) + lead_removal(m2, y, geom.face_width)
              + pair.misalignment * y / geom.face_width)[None, None, :])
    zi1, zi2 = int(round(z1)), int(round(z2))
    for micro, zi in ((m1, zi1), (m2, zi2)):
        if micro.pitch_errors:
            fp = cumulative_pitch_deviation(micro.pitch_errors)
            sep = sep - fp[np.mod(pair_index, zi)][:, :, None]
    theta_real = angles * error_angle_scale
    runout = (m1.runout * np.sin(theta_real + m1.runout_phase)
              + m2.runout * np.sin(theta_real * z1 / z2 + m2.runout_phase))
    sep = sep + runout[:, None, None]
    unloaded = np.where(allowed, sep, np.inf).min(axis=(1, 2))
    # -- contact law
    n_t, n_a = torques.size, angles.size
    rho1 = np.maximum(xc, 1e-9 * p_bt)
    rho2 = np.maximum(loa - xc, 1e-9 * p_bt)
    # Weber depth h_i: contact → tooth centre line along the load line, X_c/cos α₁
    h1 = np.interp(xc, nodes, c1.half_thickness / np.cos(c1.load_angle))
    h2 = np.interp(xc, nodes, c2.half_thickness / np.cos(c2.load_angle))
    t_idx = np.repeat(np.arange(n_t), n_a)
    a_idx = np.tile(np.arange(n_a), n_t)
    force = torques[t_idx] / rb1
    delta = np.empty(n_t * n_a)
    load = np.empty((n_t * n_a,) + xi.shape[1:])
    chunk = max(1, _CHUNK_ENTRIES // (xi.shape[1] * n_sl * n_sl))
    for lo_i in range(0, n_t * n_a, chunk):
        sl = slice(lo_i, lo_i + chunk)
        ia, f = a_idx[sl], force[sl]
        if options.contact_model == "linear":
            contact = 1.0 / linear_contact_stiffness(width[ia], *mats)
        else:
            floor = 1e-6 * f[:, None, None] / max(1, n_sl)

            def contact(q, idx, ia=ia, floor=floor):
                j = ia[idx]
                return weber_secant_compliance(q, width[j], rho1[j], rho2[j], h1[j], h2[j],
                                               *mats, floor[idx])

        delta[sl], load[sl] = solve_contact(c_bend[ia], sep[ia], allowed[ia], f, contact,
                                            max_iterations=options.max_iterations)
    load = load.reshape((n_t,) + xi.shape)
    loaded = load > 1e-9 * force.reshape(n_t, n_a)[:, :, None, None]
    return {
        "ste": delta.reshape(n_t, n_a), "unloaded": unloaded,
        "pair_load": load.sum(axis=-1), "pair_index": pair_index,
        "in_contact": loaded.any(axis=-1),
        "contact_width": (loaded * width[None]).sum(axis=-1),
        "face_load": load.sum(axis=2), "face_positions": y,
    }


def loaded_ste(pair: GearPairSpec, pinion_torques, pinion_angles,
               options: STEOptions | None = None) -> LoadedSTE:
    """Loaded static transmission error of a spur, helical or spiral-bevel pair.

    Parameters
    ----------
    pair : :class:`GearPairSpec`
    pinion_torques : (n_T,) N·m, torques on the driving pinion (> 0)
    pinion_angles : (n_θ,) rad, pinion angles (θ₁ = 0: pinion/wheel tooth 0 at the pitch point
        of the mid-face section); see :func:`default_angles`
    options : :class:`STEOptions` (slices, coupling, contact law)

    Returns
    -------
    :class:`LoadedSTE`: ste [m] (n_T, n_θ) along the transverse line of action (eq. 2) or at
    the mean radius rm₁ (bevel, eq. 3), positive when the driven gear lags; loads per tooth pair
    [N] along the same direction (they sum to T/r_b1, or T/rm₁); contact state; angle span.

    Raises
    ------
    GearGeometryError (and subclasses), ModificationError, ValueError
        impossible geometry or modifications; LoadSharingError if the contact solver fails.

    Notes
    -----
    Spiral bevel pairs use the virtual cylindrical pair at the mean point (Tredgold /
    ISO 10300-1 method B1): an early-design approximation that gives mesh orders and stiffness
    magnitude but no ease-off or contact-pattern effects; use ``method: table`` with a full
    bevel loaded TCA for those.
    """
    options = options or STEOptions()
    torques = np.atleast_1d(np.asarray(pinion_torques, dtype=float))
    angles = np.atleast_1d(np.asarray(pinion_angles, dtype=float))
    if pair.kind == "spiral_bevel":
        virt = _bevel.virtual_cylindrical_pair(pair)
        geom = cylindrical_pair_geometry(virt.spec)
        scale = virt.mean_radius_1 / virt.reference_radius_1  # θ_v = θ₁ rm₁/r_v1
        tv = torques * virt.reference_radius_1 / virt.mean_radius_1
        out = cylindrical_ste(virt.spec, geom, tv, angles * scale, options,
                              error_angle_scale=1.0 / scale)
        c = np.cos(virt.transverse_pressure_angle)
        ste, unloaded = out["ste"] / c, out["unloaded"] / c
        pair_load, face_load = out["pair_load"] * c, out["face_load"] * c
        ref = virt.mean_radius_1
        info = {**_info(geom), "virtual_teeth": virt.virtual_teeth,
                "ste_direction": "tangent to the mean pitch circle at rm1 (eq. 3)",
                "normal_load_factor": 1.0 / (c * np.cos(virt.base_helix_angle))}
    else:
        geom = cylindrical_pair_geometry(pair)
        out = cylindrical_ste(pair, geom, torques, angles, options)
        ste, unloaded, pair_load = out["ste"], out["unloaded"], out["pair_load"]
        face_load = out["face_load"]
        ref = geom.pinion.base_radius
        info = {**_info(geom), "ste_direction": "transverse line of action (eq. 2)",
                "normal_load_factor": 1.0 / np.cos(geom.base_helix_angle)}
    return LoadedSTE(
        torques=torques, angles=angles, ste=ste, unloaded_ste=unloaded, pair_load=pair_load,
        pair_index=out["pair_index"], in_contact=out["in_contact"],
        contact_width=out["contact_width"], reference_radius=float(ref),
        span=angle_span(pair), kind=pair.kind, info=info, face_load=face_load,
        face_positions=out["face_positions"])


def _info(geom: CylindricalPairGeometry) -> dict:
    return {
        "transverse_contact_ratio": geom.transverse_contact_ratio,
        "overlap_ratio": geom.overlap_ratio,
        "base_pitch": geom.base_pitch,
        "base_radius_pinion": geom.pinion.base_radius,
        "base_radius_wheel": geom.wheel.base_radius,
        "working_pressure_angle": geom.working_pressure_angle,
        "centre_distance": geom.centre_distance,
        "base_helix_angle": geom.base_helix_angle,
    }
