"""Registry of result names: the units and long name of every variable the stages write.

The names follow docs/conventions.md §5. :func:`pipeline.io.write_dataset` refuses a registered
variable whose units differ from the registry, and any variable or coordinate without units; the
tests open every file a run produced and check it against this table. ``config/README.md``
lists the main ones.

Units are written in the plain form that UDUNITS and pint both read (``N/m``, ``N*m``), except
for variables whose components differ (``N or N*m`` for the six bearing-load components, the
split stated in the files' attributes); ``1`` marks a dimensionless number, and also label
coordinates (names) that carry no unit.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ResultName:
    """A registered result variable.

    Attributes
    ----------
    units : str
    long_name : str
    complex_valued : bool
        True for one-sided complex line amplitudes (written with ``auto_complex=True``).
    """

    units: str
    long_name: str
    complex_valued: bool = False


#: values of the ``component`` coordinate: the six load components in the housing frame, in
#: the DoF order u v w θx θy θz (forces [N], then moments [N*m]); the one list the model,
#: modes, response, spectra and export files and the dynamics output operators use
COMPONENTS: tuple[str, ...] = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")

RESULTS: dict[str, ResultName] = {
    # --- coordinates -------------------------------------------------------------------
    "pinion_angle": ResultName("rad", "angular position of the driving gear (pinion)"),
    "driver_torque": ResultName("N*m", "mean torque on the driving gear of the mesh"),
    "order": ResultName("1", "harmonic order in mesh orders (1 = mesh frequency)"),
    "speed": ResultName("rpm", "input shaft speed"),
    "mode": ResultName("1", "mode number"),
    "line": ResultName("1", "spectral line index"),
    "mesh": ResultName("1", "gear mesh name"),
    "bearing": ResultName("1", "bearing name"),
    "component": ResultName("1", "load component in the housing frame (Fx Fy Fz Mx My Mz)"),
    # --- ste and stiffness stages ------------------------------------------------------
    "ste": ResultName("m", "loaded static transmission error along the STE direction"),
    "ste_harmonic": ResultName("m", "loaded STE line amplitude by mesh order", True),
    "ste_peak_to_peak": ResultName("m", "peak-to-peak loaded static transmission error"),
    "mean_ste": ResultName("m", "mean loaded static transmission error"),
    "mesh_stiffness": ResultName("N/m", "mesh stiffness dT/(r dSTE) (eq. 4-6)"),
    "mesh_row_stiffness_harmonic": ResultName(
        "N/m", "stiffness line amplitude of the mesh row (slice) from the tooth contact's face "
        "distribution (one-sided, peak)", True),
    "mesh_row_ste_harmonic": ResultName(
        "m", "STE line amplitude of the mesh row (slice): the mesh STE plus the row's "
        "effective separation from the tooth contact (one-sided, peak)", True),
    "mesh_row_contact_load": ResultName(
        "N", "mean tooth-contact load of the mesh row on rigid supports"),
    "mesh_face_resolved": ResultName(
        "1", "the mesh rows carry their own stiffness and STE lines from the tooth contact "
        "(1) or uniform shares of the mesh's lines (0)"),
    "mesh_stiffness_harmonic": ResultName(
        "N/m", "mesh stiffness line amplitude by mesh order (one-sided, peak)", True
    ),
    "mean_mesh_stiffness": ResultName("N/m", "mean mesh stiffness over the angle span"),
    "fourier_convergence": ResultName(
        "1", "convergence of the Fourier lines: largest change of a stored line between the "
        "last two refinements, relative to the largest fluctuating line"
    ),
    "fourier_nodes_per_period": ResultName(
        "1", "points per mesh period behind the Fourier lines (quadrature nodes or samples)"
    ),
    "mesh_stiffness_peak_to_peak": ResultName("N/m", "peak-to-peak mesh stiffness"),
    "normal_load": ResultName("N", "transmitted load along the STE measuring direction"),
    "measuring_radius": ResultName(
        "m", "radius of the STE measuring direction (base radius rb1, or mean radius rm1)"
    ),
    "input_torque": ResultName("N*m", "input torque of the drive train"),
    "pinion_teeth": ResultName("1", "number of teeth of the driving gear"),
    "angle_span": ResultName("rad", "pinion angle span covered by the signal"),
    "iso_single_stiffness": ResultName("N/m", "ISO 6336-1 single-pair stiffness c' b"),
    "iso_mesh_stiffness": ResultName("N/m", "ISO 6336-1 mean mesh stiffness c_gamma_alpha b"),
    "unloaded_ste": ResultName("m", "unloaded (kinematic) transmission error"),
    "tooth_pair_load": ResultName("N", "load of each tooth pair along the STE direction"),
    "tooth_pair_in_contact": ResultName("1", "tooth pair carries load (1) or not (0)"),
    "tooth_pair_index": ResultName("1", "tooth pair number k (pinion tooth k mod z1)"),
    "face_load": ResultName("N", "load of each thin slice of the face (all tooth pairs) along "
                            "the STE direction"),
    "face_stiffness": ResultName("N/m", "tangent mesh stiffness of each thin slice of the face "
                                 "(slice form of eq. 5: its load increment over the STE's)"),
    "face_position": ResultName("m", "face position of the thin slice centre from mid face, "
                                "along the driver axis vector"),
    # --- later stages (docs/conventions.md §5) -----------------------------------------
    "natural_frequency": ResultName("Hz", "natural frequency"),
    "damping_ratio": ResultName("1", "modal damping ratio"),
    "mesh_energy_ratio": ResultName("1", "mesh strain-energy ratio of the mode"),
    "frequency": ResultName("Hz", "frequency of the spectral line"),
    "mesh_order": ResultName("1", "mesh order of the spectral line for each mesh"),
    "shaft_order": ResultName("1", "shaft rotation order of the spectral line for each shaft "
                              "(frequency = sum mesh_order*fe + sum shaft_order*f_shaft)"),
    "shaft": ResultName("1", "shaft name"),
    "bearing_load": ResultName(
        "N or N*m", "load of the shaft on the housing at the bearing, K_B q + C_B dq/dt "
        "(line amplitude)", True
    ),
    "bearing_load_elastic": ResultName(
        "N or N*m", "elastic part K_B q of the load of the shaft on the housing at the bearing "
        "(line amplitude)", True
    ),
    "dynamic_transmission_error": ResultName(
        "m", "dynamic transmission error (line amplitude)", True
    ),
    "mesh_force": ResultName("N", "dynamic mesh force, elastic and viscous (line amplitude)",
                             True),
    "minimum_mesh_force": ResultName(
        "N", "smallest total mesh force over the steady-state period"),
    "contact_margin": ResultName(
        "1", "smallest mesh force over the period divided by the static mesh force "
        "(0: contact loss)"),
    "contact_loss": ResultName(
        "1", "1: the mesh force reaches zero within the period (tooth separation, linear "
        "model not valid); 0: contact kept"),
    "stability_margin": ResultName(
        "1", "largest Floquet growth rate max Re(s)/(2 pi fe) of the free vibrations, fe of the "
        "first mesh (> 0: parametrically unstable, no steady state; < 0: they decay)"
    ),
}

#: what every bearing load of the pipeline is (written in the response files, the export and
#: the report)
BLOCKED_FORCES = ("blocked forces: loads of the shafts on a rigid housing (bearing outer rings "
                  "fixed), elastic and viscous bearing forces K_B q + C_B dq/dt; a flexible "
                  "housing changes them where its modes couple with the train")


def lookup(name: str) -> ResultName:
    """The registered units and long name of ``name`` (KeyError if unregistered)."""
    return RESULTS[name]


def attrs(name: str) -> dict[str, str]:
    """``{"units": ..., "long_name": ...}`` of a registered name, for xarray ``attrs``."""
    entry = RESULTS[name]
    return {"units": entry.units, "long_name": entry.long_name}
