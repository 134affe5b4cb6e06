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


def _triplets(prefix: str, units: str, what: str) -> dict[str, ResultName]:
    """Entries of the COO triplets ``prefix_row/col/value`` of a sparse matrix
    (:func:`pipeline.stages.model.triplets`)."""
    return {
        f"{prefix}_row": ResultName("1", f"row (global DoF index) of the {what} entries"),
        f"{prefix}_col": ResultName("1", f"column (global DoF index) of the {what} entries"),
        f"{prefix}_value": ResultName(units, f"{what} entries (COO triplets, duplicates summed)"),
    }


#: complex line variables of the response stage that the spectra stage derives values from:
#: name -> (units, level reference or None, what)
SIGNALS: dict[str, tuple[str, str | None, str]] = {
    "bearing_load": ("N or N*m", "1 N (Fx Fy Fz) / 1 N*m (Mx My Mz)",
                     "load of the shaft on the housing at the bearing"),
    "mesh_force": ("N", "1 N", "dynamic mesh force"),
    "dynamic_transmission_error": ("m", None, "dynamic transmission error"),
}


def _signal_entries(name: str, units: str, ref: str | None, what: str) -> dict[str, ResultName]:
    """Entries of the values the spectra stage derives from the signal ``name``
    (:func:`pipeline.signal.line_spectra.compute_spectra`)."""
    out = {
        f"{name}_magnitude": ResultName(units, f"{what}: line magnitude |X| (peak)"),
        f"{name}_phase": ResultName("degree", f"{what}: line phase arg X at t = 0"),
        f"{name}_time": ResultName(units, f"{what}: reconstructed time history over the window"),
        f"{name}_rms": ResultName(units, f"{what}: RMS over the common period (from the lines, "
                                  "mean included)"),
        f"{name}_peak_to_peak": ResultName(units, f"{what}: peak-to-peak of the reconstructed "
                                           "history over the window"),
        f"{name}_dominant_line": ResultName("1", f"{what}: merged line index of the dominant "
                                            "lines (−1 = none/unstable)"),
        f"{name}_dominant_magnitude": ResultName(units, f"{what}: magnitude of the dominant "
                                                 "lines"),
        f"{name}_dominant_frequency": ResultName("Hz", f"{what}: frequency of the dominant "
                                                 "lines"),
    }
    if ref is not None:
        out[f"{name}_level"] = ResultName("dB", f"{what}: line level 20 log10(X_rms/X_ref), "
                                          f"re {ref} RMS")
    return out


_DRIVER_FORCES = ("tangential", "radial", "axial")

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
    # --- gear and mesh summary of the ste stage (pipeline.gears.summary) ---------------
    "gear": ResultName("1", "gear name (the mesh's driver, then its driven gear)"),
    "gear_teeth": ResultName("1", "number of teeth z"),
    "gear_profile_shift": ResultName("1", "profile shift coefficient x"),
    "reference_diameter": ResultName(
        "m", "reference diameter d = z m_n / cos(beta) (bevel: of the virtual cylindrical gear)"),
    "tip_diameter": ResultName(
        "m", "tip diameter d_a = d + 2 (h_aP* + x) m_n (bevel: of the virtual cylindrical gear)"),
    "root_diameter": ResultName(
        "m", "root diameter d_f = d - 2 (h_fP* - x) m_n (bevel: of the virtual cylindrical "
        "gear)"),
    "base_diameter": ResultName(
        "m", "base diameter d_b = d cos(alpha_t) (bevel: of the virtual cylindrical gear)"),
    "normal_module": ResultName("m", "normal module m_n (bevel: mean normal module m_mn)"),
    "normal_pressure_angle": ResultName("rad", "normal pressure angle alpha_n of the basic rack"),
    "helix_angle": ResultName("rad", "reference helix angle beta (bevel: mean spiral angle "
                              "beta_m)"),
    "face_width": ResultName("m", "common face width b of the pair"),
    "transverse_pressure_angle": ResultName(
        "rad", "transverse pressure angle alpha_t (bevel: of the virtual cylindrical pair)"),
    "centre_distance": ResultName(
        "m", "operating centre distance a_w the gears need (tight mesh unless given; bevel: "
        "virtual centre distance a_v)"),
    "working_pressure_angle": ResultName(
        "rad", "working transverse pressure angle alpha_wt (bevel: of the virtual pair)"),
    "transverse_contact_ratio": ResultName(
        "1", "transverse contact ratio epsilon_alpha (bevel: of the virtual pair)"),
    "overlap_ratio": ResultName("1", "overlap ratio epsilon_beta = b sin(beta) / (pi m_n)"),
    "total_contact_ratio": ResultName("1", "total contact ratio epsilon_alpha + epsilon_beta"),
    "shaft_angle": ResultName("rad", "bevel shaft angle Sigma"),
    "outer_transverse_module": ResultName("m", "bevel outer transverse module m_et"),
    "outer_cone_distance": ResultName("m", "bevel outer cone distance R_e"),
    "mean_cone_distance": ResultName("m", "bevel mean cone distance R_m = R_e - b/2"),
    "pitch_angle": ResultName("rad", "bevel pitch cone angle delta"),
    "outer_pitch_diameter": ResultName("m", "bevel outer pitch diameter d_e = z m_et"),
    "mean_pitch_diameter": ResultName("m", "bevel mean pitch diameter d_m = d_e R_m / R_e"),
    "mean_tip_diameter": ResultName("m", "bevel tip diameter at the mean point d_m + 2 h_am "
                                    "cos(delta)"),
    "mean_root_diameter": ResultName("m", "bevel root diameter at the mean point d_m - 2 h_fm "
                                     "cos(delta)"),
    "apex_to_mean_point": ResultName(
        "m", "bevel: distance R_m cos(delta) from the pitch apex along the gear axis to the "
        "foot of the mean point"),
    "virtual_teeth": ResultName("1", "bevel virtual number of teeth z_v = z / cos(delta)"),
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
        "(line amplitude; derived from bearing_load on read, "
        "pipeline.stages.response.elastic_bearing_load)", True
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

    # --- model stage (pipeline.stages.model) --------------------------------------------------
    "dof": ResultName("1", "global DoF index (node * 6 + DoF)"),
    "xyz": ResultName("1", "housing-frame axis"),
    "component_2": ResultName("1", "second index of a 6x6 matrix (u v w theta_x theta_y "
                              "theta_z)"),
    "end": ResultName("1", "end of a two-node element"),
    "mesh_dof": ResultName("1", "DoF of D"),
    **_triplets("mass", "SI (kg, kg*m, kg*m^2 by DoF pair)", "mass matrix M"),
    **_triplets("stiffness", "SI (N/m, N/rad, N*m/rad by DoF pair)",
                "mean stiffness matrix K (mean mesh stiffness included)"),
    **_triplets("damping", "SI (N*s/m, N*s/rad, N*m*s/rad by DoF pair)",
                "damping matrix C (bearings, meshes, internal group damping)"),
    **_triplets("gyroscopic", "SI (kg*m^2 per rad/s of shaft speed)",
                "gyroscopic matrix per unit speed of its shaft"),
    "gyroscopic_shaft": ResultName("1", "index into the shaft coordinate of each gyroscopic "
                                   "entry"),
    "dof_node": ResultName("1", "node index of the DoF"),
    "dof_shaft": ResultName("1", "shaft of the DoF"),
    "dof_station": ResultName("m", "station of the DoF's node along its shaft"),
    "dof_position": ResultName("m", "housing-frame position of the DoF's node"),
    "dof_name": ResultName("1", "DoF name (u, v, w translations; theta_x/y/z small rotations)"),
    "bearing_nodes": ResultName("1", "node of the bearing and other node (-1: ground)"),
    "bearing_stiffness": ResultName("SI (N/m, N/rad, N*m/rad)",
                                    "6x6 bearing stiffness in the housing frame"),
    "bearing_damping": ResultName("SI (N*s/m, N*s/rad, N*m*s/rad)",
                                  "6x6 bearing damping in the housing frame"),
    "mesh_vector": ResultName("SI (1 for translations, m for rotations)", "mesh vector D: "
                              "delta = D q over the 12 DoFs of the two gear nodes"),
    "mesh_nodes": ResultName("1", "driver and driven gear nodes"),
    "mesh_damping": ResultName("N*s/m", "mesh damping c_m"),
    "mesh_point": ResultName("m", "mesh point (pitch or mean point)"),
    "mesh_direction": ResultName("1", "force direction w of the driver on the driven gear, "
                                 "unit component along the STE direction"),
    **{f"mesh_driver_{kind}": ResultName("1", f"{kind} force on the driver per unit normal "
                                         "load") for kind in _DRIVER_FORCES},
    "shaft_speed_ratio": ResultName("1", "shaft spin per unit input spin (about each shaft's "
                                    "axis vector)"),
    "kinematic_mode": ResultName("1", "rigid kinematic mode (null space of K, unit norm)"),
    "static_displacement": ResultName("SI (m, rad)", "static displacement under the mean "
                                      "torque"),
    "mean_mesh_force": ResultName("N", "mean mesh force k D q along the STE direction"),
    "mean_bearing_load": ResultName("N or N*m", "mean load of the shaft on the housing at the "
                                    "bearing (Fx Fy Fz N, Mx My Mz N*m)"),
    "output_torque": ResultName("N*m", "reaction torque at the output about the output shaft "
                                "axis"),
    "input_node": ResultName("1", "node where the input torque enters"),
    "output_node": ResultName("1", "node where the output reaction is taken"),
    "mesh_row_mesh": ResultName("1", "index into the mesh coordinate of each mesh row (slice)"),
    "mesh_row_position": ResultName("m", "face position of the row from the mesh point, along "
                                    "the driver axis vector (bevel: towards the heel)"),
    "mesh_row_vector": ResultName("SI (1 for translations, m for rotations)", "mesh vector D_r "
                                  "of the row: delta_r = D_r q over the 12 DoFs of the two "
                                  "gear nodes"),
    "mesh_row_lever_ratio": ResultName("1", "torsional lever of the row over that of the mesh "
                                       "point (1 for cylindrical gears; cone distance ratio "
                                       "for bevel slices)"),
    "mesh_row_stiffness": ResultName("N/m", "mean stiffness of the row (share of the mean mesh "
                                     "stiffness)"),
    "mesh_row_gap": ResultName("m", "initial separation of the row from lead modifications and "
                               "misalignment (zero mean over the mesh)"),
    "mean_mesh_row_load": ResultName("N", "static load of the row k_r (D_r q - e_r); negative: "
                                     "the slice opens"),
    "mesh_open_slices": ResultName("1", "slices with a negative static load (the linear "
                                   "distributed element is not valid there)"),
    "mesh_load_centroid": ResultName("m", "face position of the static mesh load resultant "
                                     "from the mesh point"),
    # --- damping of the basis stage (pipeline.study.damping) ---------------------------------
    "damping_group": ResultName("1", "element group of the damping"),
    "damping_group_kind": ResultName("1", "kind of element group (shaft elements, mesh, "
                                     "bearing or coupling)"),
    "damping_stiffness_coefficient": ResultName(
        "s", "stiffness-proportional damping beta_g of the group: C += beta_g K_g "
        "(rayleigh_stiffness and the modal-ratio fit)"),
    "damping_mass_coefficient": ResultName(
        "1/s", "relative-mass damping alpha_s of a shaft: C += alpha_s M~_s, the shaft's mass "
        "without its rigid motions (modal-ratio fit)"),
    "damping_fit_frequency": ResultName("Hz", "natural frequency of a mean-system mode of the "
                                        "modal-ratio fit"),
    "damping_fit_ratio": ResultName("1", "modal damping ratio the fitted group damping adds to "
                                    "the mode"),
    # --- basis and modes stages (pipeline.stages.basis, pipeline.stages.modes) -------------
    "rigid_mode": ResultName("1", "rigid (zero-frequency) motion number"),
    "mode_shape": ResultName("SI (m or rad per sqrt(kg))", "mass-normalised mode shape of the "
                             "mean system"),
    "rigid_shape": ResultName("SI (m or rad per sqrt(kg))", "M-orthonormal zero-frequency "
                              "(kinematic) motion"),
    "rigid_mode_shape": ResultName("SI (m or rad per sqrt(kg))", "M-orthonormal zero-frequency "
                                   "(kinematic) motion"),
    "track": ResultName("1", "Campbell track (complex mode followed over speed by MAC, "
                        "numbered at the first speed)"),
    "motion": ResultName("1", "motion type about the shaft axis"),
    "critical": ResultName("1", "critical crossing, ranked by mesh energy ratio"),
    "mean_natural_frequency": ResultName("Hz", "natural frequency of the mean system (no "
                                         "speed)"),
    "shaft_strain_energy": ResultName("1", "strain-energy fraction in the shaft"),
    "bearing_strain_energy": ResultName("1", "strain-energy fraction in the bearing"),
    "kinetic_energy": ResultName("1", "kinetic-energy fraction of the shaft"),
    "motion_energy": ResultName("1", "kinetic-energy fraction by motion type about each "
                                "shaft's axis"),
    "modal_bearing_load": ResultName("SI (N or N*m per unit modal amplitude)", "bearing load "
                                     "of the mode shape (shaft on housing)"),
    "mode_label": ResultName("1", "mode type and dominant shaft"),
    "whirl_index": ResultName("1", "whirl index (+1 forward, -1 backward)"),
    "whirl": ResultName("1", "whirl direction"),
    "campbell_mesh_energy_ratio": ResultName("1", "mesh energy ratio of the complex mode"),
    "tracking_mac": ResultName("1", "MAC with the same mode at the previous speed"),
    "tracked_mean_mode": ResultName("1", "mean-system mode with the largest share"),
    "mesh_frequency_per_rpm": ResultName("Hz/rpm", "mesh frequency per input rpm"),
    "mesh_ratio_sum": ResultName("1", "sum over the kept modes of the mesh energy ratio (1 for "
                                 "all modes of a train free in torsion)"),
    "mesh_coverage": ResultName("1", "share of the mesh's static compliance captured by the "
                                "kept modes, sum_kept rho / (k D K+ D^T)"),
    "critical_speed": ResultName("rpm", "input speed of the crossing h fe_m = f_j"),
    "critical_frequency": ResultName("Hz", "frequency of the crossing"),
    "critical_track": ResultName("1", "Campbell track of the crossing"),
    "critical_mode": ResultName("1", "mean-system mode of the crossing (largest share of the "
                                "tracked complex mode)"),
    "critical_mesh": ResultName("1", "mesh of the crossing"),
    "critical_harmonic": ResultName("1", "mesh harmonic h of the crossing"),
    "critical_mesh_energy_ratio": ResultName("1", "mesh energy ratio rho_j,m"),
    "critical_damping_ratio": ResultName("1", "damping ratio of the mode"),
    "critical_whirl": ResultName("1", "whirl of the mode at the crossing"),
    "critical_label": ResultName("1", "mode label"),
    # --- response stage (pipeline.stages.response) -------------------------------------------
    "mesh_frequency": ResultName("Hz", "mesh frequency fe"),
    "bearing_position": ResultName("m", "housing-frame position of the bearing node"),
    "stable": ResultName("1", "1: stable periodic steady state; 0: none (parametrically "
                         "unstable, or a time integration that did not become periodic; "
                         "amplitudes not valid)"),
    "stability_reason": ResultName("1", "why a speed was flagged"),
    # --- findings stage (pipeline.stages.findings) -------------------------------------------
    "finding": ResultName("1", "rank of the finding (0 = the largest line of the study)"),
    "finding_case": ResultName("1", "case of the line"),
    "finding_torque": ResultName("N*m", "input torque of the line's peak"),
    "finding_speed": ResultName("rpm", "input speed of the line's peak"),
    "finding_block": ResultName("1", "speed block of the line's peak"),
    "finding_bearing": ResultName("1", "bearing of the line"),
    "finding_component": ResultName("1", "load component of the line (Fx Fy Fz in N, Mx My Mz "
                                    "in N*m)"),
    "finding_order_label": ResultName("1", "order label of the line (ASCII, as exported)"),
    "finding_frequency": ResultName("Hz", "frequency of the line at its peak"),
    "finding_level": ResultName("N or N*m", "peak amplitude |X| of the line (dynamic, above "
                                "the noise floor)"),
    "finding_level_db": ResultName("dB", "level 20 log10(|X|/sqrt(2) / 1 N or 1 N*m) of the "
                                   "line"),
    "finding_mode": ResultName("1", "mode of largest in-phase share of the line (mean-system "
                               "mode index, as in the modes file)"),
    "finding_mode_label": ResultName("1", "label of the dominant mode"),
    "finding_mode_frequency": ResultName("Hz", "natural frequency of the dominant mode (mean "
                                         "system)"),
    "finding_mode_mesh_energy_ratio": ResultName("1", "mesh energy ratio rho of the dominant "
                                                 "mode (the line's mesh; the largest over the "
                                                 "meshes for a combination line)"),
    "finding_mode_damping_ratio": ResultName("1", "modal damping ratio zeta of the dominant "
                                             "mode"),
    "finding_mode_share": ResultName("1", "share Re(c_j conj(Y))/|Y|^2 of the dominant mode "
                                     "in the line"),
    "finding_residual_share": ResultName("1", "share of the static residual (truncated modes) "
                                         "in the line"),
    "finding_critical": ResultName("1", "1: a critical crossing (a critical-speed row of the "
                                   "line's mesh, harmonic and dominant mode within one speed "
                                   "step)"),
    "finding_critical_row": ResultName("1", "row of the modes file's critical-speed table "
                                       "(critical index; -1: none)"),
    "finding_critical_speed": ResultName("rpm", "critical speed of that row (NaN: none)"),
    "finding_closure": ResultName("1", "|Y - sum of modal contributions - residual| / |Y| of "
                                  "the rerun line"),
    "finding_rerun_deviation": ResultName("1", "|Y_rerun - Y_file| / |Y_file| of the line"),
    "overall": ResultName("1", "row of the overall dynamic levels (case, bearing, "
                          "component)"),
    "overall_case": ResultName("1", "case"),
    "overall_bearing": ResultName("1", "bearing"),
    "overall_component": ResultName("1", "load component"),
    "overall_rms": ResultName("N or N*m", "largest RMS over speed and torque of the dynamic "
                              "lines above the noise floor (mean excluded)"),
    "overall_level_db": ResultName("dB", "level 20 log10(RMS / 1 N or 1 N*m) of overall_rms"),
    "overall_speed": ResultName("rpm", "input speed of the largest RMS"),
    "overall_torque": ResultName("N*m", "input torque of the largest RMS"),
    # --- spectra stage (pipeline.signal.line_spectra) and its export -------------------
    "order_label": ResultName("1", "order label of the line (fe1 = first mesh, ...)"),
    "cycle_fraction": ResultName("1", "fraction of the reconstruction window (time/period)"),
    "rank": ResultName("1", "rank of the line by magnitude"),
    "sideband_shaft": ResultName("1", "shafts whose rotation orders label sidebands "
                                 "(f_<shaft> in the labels)"),
    "line_multiplicity": ResultName("1", "number of lattice lines summed into the line"),
    "merged_line": ResultName("1", "merged line of every response-file line (the lines the "
                              "spectra file leaves to the response file are summed by it, "
                              "pipeline.signal.spectra_file)"),
    "order_aliases": ResultName("1", "order labels of every lattice line summed into the "
                                "line"),
    "base_frequency": ResultName("Hz", "base frequency f0 (gcd of the line frequencies); NaN "
                                 "when not commensurate within tolerance"),
    "period": ResultName("s", "reconstruction window: one common period 1/f0, or the long "
                         "window when period_is_exact = 0"),
    "period_is_exact": ResultName("1", "1 = window is one exact common period of all lines"),
    "time": ResultName("s", "time of the reconstructed histories (t = 0 at pinion angle 0)"),
    "history_speed": ResultName("rpm", "input shaft speeds whose time histories are stored "
                                "(spectra.time_histories_rpm)"),
    # --- export NetCDF (pipeline.stages.export): plain floats, forces and moments apart ---
    "force_component": ResultName("1", "bearing force component in the housing frame "
                                  "(Fx Fy Fz)"),
    "moment_component": ResultName("1", "bearing moment component in the housing frame "
                                   "(Mx My Mz)"),
    "bearing_force_real": ResultName("N", "bearing force of the shaft on the housing: real "
                                     "part of the one-sided complex peak amplitude"),
    "bearing_force_imag": ResultName("N", "bearing force of the shaft on the housing: "
                                     "imaginary part of the one-sided complex peak amplitude"),
    "bearing_moment_real": ResultName("N*m", "bearing moment of the shaft on the housing: real "
                                      "part of the one-sided complex peak amplitude"),
    "bearing_moment_imag": ResultName("N*m", "bearing moment of the shaft on the housing: "
                                      "imaginary part of the one-sided complex peak "
                                      "amplitude"),
    **{key: entry for name, signal in SIGNALS.items()
       for key, entry in _signal_entries(name, *signal).items()},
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
