"""The gear pair of a ste slice as the analytic tooth-contact model's typed inputs (SI).

:func:`analytic_pair` turns the driver and driven gears, their materials and the mesh's
analytic excitation block of a config slice (:func:`pipeline.study.slices.ste_slice`) into a
:class:`pipeline.gears.spec.GearPairSpec` and :class:`pipeline.gears.spec.STEOptions`
(degrees → radians). The ``ste`` stage and the configuration check of the analytic model
(:mod:`pipeline.study.checks`) both use it, so the check runs the model the stage runs.
"""

from __future__ import annotations

import math

from pipeline.gears.spec import GearPairSpec, Material, MicroGeometry, STEOptions


def _micro(entry: dict | None):
    """A :class:`pipeline.gears.spec.MicroGeometry` from a config block (deg → rad)."""
    entry = dict(entry or {})
    phase = math.radians(entry.pop("runout_phase_deg", 0.0))
    return MicroGeometry(**entry, runout_phase=phase)


def analytic_pair(piece: dict):
    """The analytic model's pair and options from a ste slice (the config boundary, SI)."""
    g1, g2 = piece["gears"]["driver"], piece["gears"]["driven"]
    m1, m2 = piece["materials"]["driver"], piece["materials"]["driven"]
    excitation = piece["mesh_config"]["excitation"]
    modifications = excitation.get("modifications", {})
    bevel = g1["kind"] == "spiral_bevel"
    pair = GearPairSpec(
        teeth=(g1["teeth"], g2["teeth"]),
        normal_module=None if bevel else g1["module"],
        normal_pressure_angle=math.radians(g1["pressure_angle_deg"]),
        helix_angle=math.radians(g1.get("helix_angle_deg", 0.0)),
        profile_shift=(g1.get("profile_shift", 0.0), g2.get("profile_shift", 0.0)),
        addendum_coefficient=(g1.get("addendum_coefficient", 1.0),
                              g2.get("addendum_coefficient", 1.0)),
        dedendum_coefficient=(g1.get("dedendum_coefficient", 1.25),
                              g2.get("dedendum_coefficient", 1.25)),
        tip_radius_coefficient=(g1.get("tool_tip_radius_coefficient", 0.25),
                                g2.get("tool_tip_radius_coefficient", 0.25)),
        face_width=min(g1["face_width"], g2["face_width"]),
        bore_diameter=(g1.get("bore_diameter", 0.0), g2.get("bore_diameter", 0.0)),
        materials=tuple(Material(youngs_modulus=m["youngs_modulus"],
                                 poisson_ratio=m["poisson_ratio"]) for m in (m1, m2)),
        kind=g1["kind"],
        outer_transverse_module=g1["module"] if bevel else None,
        mean_spiral_angle=math.radians(g1.get("spiral_angle_deg", 0.0)) if bevel else None,
        shaft_angle=math.radians(piece["shaft_angle_deg"]) if bevel else None,
        micro=(_micro(modifications.get("driver")), _micro(modifications.get("driven"))),
        misalignment=excitation.get("misalignment", 0.0),
        helix_sense=int(piece.get("helix_sense", 1)),
    )
    options = STEOptions(slices=excitation.get("slices", 20),
                         coupling_length=excitation.get("coupling_length"),
                         contact_model=excitation.get("contact_model", "weber"))
    return pair, options
