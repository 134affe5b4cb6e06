"""The gear pair of a ste slice as the analytic tooth-contact model's typed inputs (SI).

:func:`analytic_excitation` turns the driver and driven gears, their materials and the mesh's
analytic excitation block of a config slice (:func:`pipeline.study.slices.ste_slice`) into an
:class:`AnalyticExcitation`: a :class:`pipeline.gears.spec.GearPairSpec`, the
:class:`pipeline.gears.spec.STEOptions` (degrees → radians) and whether the stage writes the
thin-slice loads. The ``ste`` stage (through :func:`pipeline.study.ste_inputs.ste_inputs`) and
the configuration check of the analytic model (:mod:`pipeline.study.checks`) both use it, so
the check runs the model the stage runs.

The schema fills in every gear key with a default (``helix_angle_deg``, ``profile_shift``,
...) and every micro-geometry key of a given ``modifications.<role>`` block, so those are
read with ``[key]``. The analytic keys without a schema default (``modifications``,
``misalignment``, ``slices``, ``contact_model``, ``coupling_length``) take the defaults of
:class:`~pipeline.gears.spec.GearPairSpec`, :class:`~pipeline.gears.spec.MicroGeometry` and
:class:`~pipeline.gears.spec.STEOptions` when absent: they are passed only when given.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from pipeline.gears.spec import GearPairSpec, Material, MicroGeometry, STEOptions

#: keys of an analytic excitation block passed to :class:`STEOptions` when given
OPTION_KEYS = ("slices", "coupling_length", "contact_model")


@dataclass(frozen=True)
class AnalyticExcitation:
    """Inputs of the analytic tooth-contact model for one mesh (SI, angles in rad).

    Attributes
    ----------
    pair : :class:`pipeline.gears.spec.GearPairSpec`
    options : :class:`pipeline.gears.spec.STEOptions`
    face_resolved : bool
        The stage writes the load of every thin slice of the face (``face_load``): a
        cylindrical pair whose mesh element is distributed over the face width
        (``meshes.<name>.slices`` ≥ 2), so that the stiffness stage can give each slice row
        its own stiffness and STE lines (helix phase, lead modifications, misalignment).
        Bevel pairs keep uniform shares: the virtual cylindrical pair has no cone geometry
        along the face.
    """

    pair: GearPairSpec
    options: STEOptions
    face_resolved: bool


def _micro(entry: Mapping | None) -> MicroGeometry:
    """A :class:`pipeline.gears.spec.MicroGeometry` from a ``modifications.<role>`` block
    (``runout_phase_deg`` deg → ``runout_phase`` rad); none given: no modification."""
    if entry is None:
        return MicroGeometry()
    fields = dict(entry)
    phase = math.radians(fields.pop("runout_phase_deg"))
    return MicroGeometry(**fields, runout_phase=phase)


def analytic_pair(piece: Mapping) -> tuple[GearPairSpec, STEOptions]:
    """The analytic model's pair and options from a ste slice (the config boundary, SI)."""
    g1, g2 = piece["gears"]["driver"], piece["gears"]["driven"]
    m1, m2 = piece["materials"]["driver"], piece["materials"]["driven"]
    excitation = piece["mesh_config"]["excitation"]
    modifications = excitation.get("modifications") or {}
    bevel = g1["kind"] == "spiral_bevel"
    extra = {"misalignment": excitation["misalignment"]} if "misalignment" in excitation else {}
    pair = GearPairSpec(
        teeth=(g1["teeth"], g2["teeth"]),
        normal_module=None if bevel else g1["module"],
        normal_pressure_angle=math.radians(g1["pressure_angle_deg"]),
        helix_angle=math.radians(g1["helix_angle_deg"]),
        profile_shift=(g1["profile_shift"], g2["profile_shift"]),
        addendum_coefficient=(g1["addendum_coefficient"], g2["addendum_coefficient"]),
        dedendum_coefficient=(g1["dedendum_coefficient"], g2["dedendum_coefficient"]),
        tip_radius_coefficient=(g1["tool_tip_radius_coefficient"],
                                g2["tool_tip_radius_coefficient"]),
        face_width=min(g1["face_width"], g2["face_width"]),
        bore_diameter=(g1["bore_diameter"], g2["bore_diameter"]),
        materials=tuple(Material(youngs_modulus=m["youngs_modulus"],
                                 poisson_ratio=m["poisson_ratio"]) for m in (m1, m2)),
        kind=g1["kind"],
        outer_transverse_module=g1["module"] if bevel else None,
        mean_spiral_angle=math.radians(g1["spiral_angle_deg"]) if bevel else None,
        shaft_angle=math.radians(piece["shaft_angle_deg"]) if bevel else None,
        micro=(_micro(modifications.get("driver")), _micro(modifications.get("driven"))),
        helix_sense=int(piece.get("helix_sense", 1)),
        **extra,
    )
    options = STEOptions(**{key: excitation[key] for key in OPTION_KEYS if key in excitation})
    return pair, options


def analytic_excitation(piece: Mapping) -> AnalyticExcitation:
    """The :class:`AnalyticExcitation` of a ste slice whose mesh has the analytic method."""
    pair, options = analytic_pair(piece)
    face = int(piece["mesh_config"]["slices"]) > 1 and pair.kind != "spiral_bevel"
    return AnalyticExcitation(pair=pair, options=options, face_resolved=face)
