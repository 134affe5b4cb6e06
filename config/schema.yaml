$schema: "https://json-schema.org/draft/2020-12/schema"
title: Gearbox noise study
description: >
  A study of the gearbox-noise pipeline. SI units everywhere (m, kg, s, N, N·m, Pa, N/m), except
  angles in degrees and rotational speeds in rpm, whose keys end in `_deg` and `_rpm`.
  Every entity has a name and references are by name. config/README.md documents every key.
type: object
additionalProperties: false
required: [materials, shafts, gears, meshes, bearings, operating]

$defs:
  name:
    type: string
    pattern: "^[A-Za-z][A-Za-z0-9_\\-]*$"
    description: "A name: a letter, then letters, digits, '_' or '-' (it becomes part of result paths)."
  vector3:
    type: array
    items: {type: number}
    minItems: 3
    maxItems: 3
  positive: {type: number, exclusiveMinimum: 0}
  non_negative: {type: number, minimum: 0}
  station:
    type: number
    minimum: 0
    x-unit: "m"
    description: "Distance along the shaft axis from the shaft origin, m."
  harmonic:
    type: object
    description: "One harmonic of the stiffness fluctuation."
    additionalProperties: false
    required: [order, amplitude]
    properties:
      order:
        type: integer
        minimum: 1
        maximum: 200
        x-unit: "1"
        description: "Harmonic order in mesh orders (1 = the mesh frequency), 1."
      amplitude:
        type: number
        minimum: 0
        maximum: 0.95
        x-unit: "1"
        description: "Amplitude relative to the mean stiffness, 1."
      phase_deg:
        type: number
        default: 0.0
        minimum: -360
        maximum: 360
        x-unit: "deg"
        description: "Phase of the harmonic at pinion angle 0, deg."
  stiffness_terms:
    type: object
    additionalProperties: false
    description: >
      Bearing stiffness (N/m, N·m/rad) or damping (N·s/m, N·m·s/rad) in the shaft's local
      frame (x = spin axis): by terms, or a full 6×6 `matrix` in the DoF order
      u, v, w, θx, θy, θz of the local frame.
    properties:
      radial: {type: number, minimum: 0, x-unit: "N/m or N·s/m", description: "Radial term (both radial directions), N/m or N·s/m; 0 when not given (no schema default, so that a `matrix` stands alone)."}
      axial: {type: number, minimum: 0, x-unit: "N/m or N·s/m", description: "Axial term, N/m or N·s/m; 0 when not given."}
      tilt: {type: number, minimum: 0, x-unit: "N·m/rad or N·m·s/rad", description: "Tilt (both tilt directions), N·m/rad or N·m·s/rad; 0 when not given."}
      torsion: {type: number, minimum: 0, x-unit: "N·m/rad or N·m·s/rad", description: "Torsion about the spin axis, N·m/rad or N·m·s/rad; 0 when not given."}
      radial_tilt: {type: number, x-unit: "N/rad or N·s/rad", description: "Cross term radial force ↔ tilt (k_v,θz = −k_w,θy), N/rad or N·s/rad; 0 when not given."}
      matrix:
        type: array
        minItems: 6
        maxItems: 6
        items: {type: array, minItems: 6, maxItems: 6, items: {type: number}}
        x-unit: "SI"
        description: "Full symmetric 6×6 matrix in the local frame (replaces the terms), SI."
  station_ref:
    type: object
    additionalProperties: false
    required: [shaft, station]
    properties:
      shaft: {$ref: "#/$defs/name", description: "Name of a shaft."}
      station: {$ref: "#/$defs/station"}
  excitation:
    type: object
    required: [method]
    description: "How the static transmission error of the pair is obtained."
    properties:
      method:
        type: string
        enum: [synthetic, table, analytic]
        description: "synthetic: the paper's section 5 signals; table: STE from an external tooth-contact code; analytic: computed from the tooth geometry."
      mean_stiffness:
        $ref: "#/$defs/positive"
        x-unit: "N/m"
        description: "synthetic: mean mesh stiffness k̄ along the STE measuring direction, N/m."
      harmonics:
        type: array
        items: {$ref: "#/$defs/harmonic"}
        default: []
        description: "synthetic: harmonics of the stiffness fluctuation, k = k̄(1 + Σ a_h f(h·z₁θ₁ + φ_h))."
      waveform:
        type: string
        enum: [sine, cosine]
        default: sine
        description: "synthetic: the function f of the harmonics (sin as in the paper, or cos)."
      file:
        type: string
        description: "table: CSV file of STE(T, θ₁) (columns torque_Nm, pinion_angle_deg, ste_m), relative to the study file."
      modifications:
        type: object
        additionalProperties: false
        description: "analytic: micro-geometry and errors of the driver and the driven gear (default: none)."
        properties:
          driver: {$ref: "#/$defs/micro_geometry"}
          driven: {$ref: "#/$defs/micro_geometry"}
      misalignment:
        type: number
        x-unit: "m"
        description: "analytic: mesh misalignment f_ma, separation difference across the face along the line of action, m (default 0)."
      slices:
        type: integer
        minimum: 1
        maximum: 200
        x-unit: "1"
        description: "analytic: thin slices across the face width (helical, bevel, lead terms), 1 (default 20)."
      contact_model:
        type: string
        enum: [weber, linear]
        description: "analytic: Hertzian contact law, load-dependent Weber line contact or the linear Yang & Sun form (default weber)."
      coupling_length:
        type: number
        minimum: 0
        x-unit: "m"
        description: "analytic: length of the elastic coupling between adjacent slices of a tooth, m (default one normal module)."
      angle_span:
        type: string
        enum: [mesh_period, revolution]
        default: mesh_period
        description: "table: the pinion angles of the table cover one mesh period (360°/z₁) or one pinion revolution (360°)."
      interpolation:
        type: string
        enum: [linear, spline]
        default: spline
        description: "table: interpolant in pinion angle, cubic spline (periodic, cut at jumps; O(h⁴), rings next to a step between two rows) or piecewise linear (never overshoots; O(h²)). A jump is two rows at one angle, the value before it first."
  micro_geometry:
    type: object
    additionalProperties: false
    description: >
      Micro-geometry and errors of one gear (analytic method). Amounts are material removals
      along the transverse line of action, m (positive = less material).
    properties:
      tip_relief: {type: number, minimum: 0, default: 0.0, x-unit: "m", description: "Tip relief amount C_a at the tip, m."}
      tip_relief_start_diameter: {type: number, exclusiveMinimum: 0, x-unit: "m", description: "Diameter where the tip relief starts, m (or tip_relief_length)."}
      tip_relief_length: {type: number, exclusiveMinimum: 0, x-unit: "m", description: "Roll length of the tip relief down from the tip, m (or tip_relief_start_diameter)."}
      tip_relief_shape: {type: string, enum: [linear, parabolic], default: linear, description: "Shape of the tip relief."}
      root_relief: {type: number, minimum: 0, default: 0.0, x-unit: "m", description: "Root relief amount C_f at the start of the active profile, m."}
      root_relief_start_diameter: {type: number, exclusiveMinimum: 0, x-unit: "m", description: "Diameter where the root relief ends, m (or root_relief_length)."}
      root_relief_length: {type: number, exclusiveMinimum: 0, x-unit: "m", description: "Roll length of the root relief up from the start of active profile, m."}
      root_relief_shape: {type: string, enum: [linear, parabolic], default: linear, description: "Shape of the root relief."}
      profile_slope: {type: number, default: 0.0, x-unit: "m", description: "Profile slope deviation f_Hα (tip end minus root end of the active profile), m."}
      profile_crowning: {type: number, default: 0.0, x-unit: "m", description: "Profile crowning C_α (parabolic, zero at mid profile), m."}
      lead_crowning: {type: number, default: 0.0, x-unit: "m", description: "Lead crowning C_β (parabolic, zero at mid face), m."}
      helix_slope: {type: number, default: 0.0, x-unit: "m", description: "Helix slope deviation f_Hβ across the face, m."}
      pitch_errors:
        type: array
        items: {type: number}
        default: []
        x-unit: "m"
        description: "Single pitch deviations f_pt of each tooth (one per tooth, mean removed), m; the STE then covers a pinion revolution."
      runout: {type: number, minimum: 0, default: 0.0, x-unit: "m", description: "Runout amplitude along the line of action (F_r/2 for an eccentricity), m."}
      runout_phase_deg: {type: number, default: 0.0, x-unit: "deg", description: "Phase of the runout at gear angle 0, deg."}
  speed_block:
    type: object
    description: "One speed block: start, stop and num, or explicit values."
    additionalProperties: false
    required: [name]
    properties:
      name: {$ref: "#/$defs/name", description: "Name of the speed block (a unit of recomputation, part of result paths)."}
      start: {type: number, exclusiveMinimum: 0, x-unit: "rpm", description: "First input-shaft speed, rpm."}
      stop: {type: number, exclusiveMinimum: 0, x-unit: "rpm", description: "Last input-shaft speed, rpm."}
      num: {type: integer, minimum: 1, maximum: 100000, x-unit: "1", description: "Number of equally spaced speeds, 1."}
      values:
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0}
        x-unit: "rpm"
        description: "Explicit input-shaft speeds, rpm (instead of start/stop/num)."

properties:
  study:
    type: object
    additionalProperties: false
    default: {}
    description: "Descriptive information on the study (name and description head the report)."
    properties:
      name: {type: string, default: study, description: "Short name of the study."}
      description: {type: string, default: "", description: "Free text."}

  materials:
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/name"}
    description: "Materials by name."
    additionalProperties:
      type: object
      description: "One material: elastic constants and density."
      additionalProperties: false
      required: [youngs_modulus, poisson_ratio, density]
      properties:
        youngs_modulus: {type: number, exclusiveMinimum: 0, maximum: 1.0e+13, x-unit: "Pa", description: "Young's modulus E, Pa."}
        poisson_ratio: {type: number, exclusiveMinimum: -1, exclusiveMaximum: 0.5, x-unit: "1", description: "Poisson's ratio ν, 1."}
        density: {type: number, exclusiveMinimum: 0, maximum: 1.0e+5, x-unit: "kg/m³", description: "Density ρ, kg/m³."}
        shear_modulus: {type: number, exclusiveMinimum: 0, x-unit: "Pa", description: "Shear modulus G, Pa (default E / (2(1 + ν)))."}

  shafts:
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/name"}
    description: "Shafts by name: axis, origin and consecutive hollow circular sections."
    additionalProperties:
      type: object
      description: "One shaft."
      additionalProperties: false
      required: [material, axis, origin, sections]
      properties:
        material: {$ref: "#/$defs/name", description: "Name of a material."}
        axis:
          $ref: "#/$defs/vector3"
          x-unit: "1"
          description: "Spin-axis direction in the housing frame (normalised), 1."
        origin:
          $ref: "#/$defs/vector3"
          x-unit: "m"
          description: "Housing-frame position of station 0, m."
        sections:
          type: array
          minItems: 1
          description: "Consecutive sections from station 0."
          items:
            type: object
            description: "One hollow circular section."
            additionalProperties: false
            required: [length, outer_diameter]
            properties:
              length: {type: number, exclusiveMinimum: 0, x-unit: "m", description: "Section length, m."}
              outer_diameter: {type: number, exclusiveMinimum: 0, x-unit: "m", description: "Outer diameter, m."}
              inner_diameter: {type: number, minimum: 0, default: 0.0, x-unit: "m", description: "Bore diameter, m (0 for solid)."}
        max_element_length: {type: number, exclusiveMinimum: 0, default: 0.02, x-unit: "m", description: "Longest shaft element, m."}
        elements_per_section: {type: integer, minimum: 1, x-unit: "1", description: "At least this many elements per section (the finer of it and max_element_length wins), 1."}

  disks:
    type: object
    default: {}
    propertyNames: {$ref: "#/$defs/name"}
    description: "Rigid disks by name: given mass properties or a geometry."
    additionalProperties:
      type: object
      description: "One rigid disk."
      additionalProperties: false
      required: [shaft, station]
      properties:
        shaft: {$ref: "#/$defs/name", description: "Name of a shaft."}
        station: {$ref: "#/$defs/station"}
        mass: {type: number, minimum: 0, x-unit: "kg", description: "Mass, kg."}
        polar_inertia: {type: number, minimum: 0, x-unit: "kg·m²", description: "Polar moment of inertia about the spin axis, kg·m²."}
        diametral_inertia: {type: number, minimum: 0, x-unit: "kg·m²", description: "Diametral moment of inertia, kg·m²."}
        width: {type: number, exclusiveMinimum: 0, x-unit: "m", description: "Width of a disk given by geometry, m."}
        outer_diameter: {type: number, exclusiveMinimum: 0, x-unit: "m", description: "Outer diameter of a disk given by geometry, m."}
        inner_diameter: {type: number, minimum: 0, default: 0.0, x-unit: "m", description: "Bore of a disk given by geometry, m."}
        material: {$ref: "#/$defs/name", description: "Material of a disk given by geometry."}

  gears:
    type: object
    minProperties: 2
    propertyNames: {$ref: "#/$defs/name"}
    description: "Gears by name."
    additionalProperties:
      type: object
      description: "One gear: tooth geometry, placement and body."
      additionalProperties: false
      required: [shaft, station, kind, teeth, module, face_width, material]
      properties:
        shaft: {$ref: "#/$defs/name", description: "Name of the shaft carrying the gear."}
        station: {$ref: "#/$defs/station", x-unit: "m", description: "Station of the gear centre node (mid-face; for bevel gears the foot of the mean point on the axis), m."}
        kind: {type: string, enum: [spur, helical, spiral_bevel], description: "Gear type."}
        teeth: {type: integer, minimum: 5, maximum: 1000, x-unit: "1", description: "Number of teeth z, 1."}
        module: {type: number, exclusiveMinimum: 0, maximum: 0.1, x-unit: "m", description: "Normal module m_n (bevel: outer transverse module m_et), m."}
        face_width: {type: number, exclusiveMinimum: 0, x-unit: "m", description: "Face width b, m."}
        pressure_angle_deg: {type: number, exclusiveMinimum: 0, maximum: 35, default: 20.0, x-unit: "deg", description: "Normal pressure angle α_n, deg."}
        helix_angle_deg: {type: number, minimum: 0, exclusiveMaximum: 45, default: 0.0, x-unit: "deg", description: "Reference helix angle β (helical), deg."}
        spiral_angle_deg: {type: number, minimum: 0, exclusiveMaximum: 60, default: 0.0, x-unit: "deg", description: "Mean spiral angle β_m (spiral bevel), deg."}
        hand: {type: string, enum: [left, right, none], default: none, description: "Helix or spiral hand (none for spur gears)."}
        profile_shift: {type: number, minimum: -1.5, maximum: 1.5, default: 0.0, x-unit: "1", description: "Profile shift coefficient x, 1."}
        addendum_coefficient: {type: number, exclusiveMinimum: 0, maximum: 2, default: 1.0, x-unit: "1", description: "Addendum of the basic rack h_aP/m_n, 1."}
        dedendum_coefficient: {type: number, exclusiveMinimum: 0, maximum: 2.5, default: 1.25, x-unit: "1", description: "Dedendum of the basic rack h_fP/m_n, 1."}
        tool_tip_radius_coefficient: {type: number, minimum: 0, maximum: 0.6, default: 0.25, x-unit: "1", description: "Tip radius of the generating tool ρ_fP/m_n, 1."}
        bore_diameter: {type: number, minimum: 0, default: 0.0, x-unit: "m", description: "Bore (rim inner) diameter of the gear body, m."}
        material: {$ref: "#/$defs/name", description: "Name of a material."}
        mass: {type: number, minimum: 0, x-unit: "kg", description: "Body mass (default from geometry), kg."}
        polar_inertia: {type: number, minimum: 0, x-unit: "kg·m²", description: "Body polar inertia (default from geometry), kg·m²."}
        diametral_inertia: {type: number, minimum: 0, x-unit: "kg·m²", description: "Body diametral inertia (default from geometry), kg·m²."}

  meshes:
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/name"}
    description: "Gear pairs in mesh, by name."
    additionalProperties:
      type: object
      description: "One gear pair in mesh."
      additionalProperties: false
      required: [driver, driven, excitation]
      properties:
        driver: {$ref: "#/$defs/name", description: "Driving gear (the pinion of eq. 1–6; power flows from it)."}
        driven: {$ref: "#/$defs/name", description: "Driven gear."}
        flank: {type: string, enum: [drive, coast], default: drive, description: "Loaded flank: drive (the input torque acts in the sense of rotation, power flows from input to output) or coast (the input torque opposes the rotation: overrun, power flows back from the output). One flank for every mesh of the train."}
        excitation: {$ref: "#/$defs/excitation"}
        damping_ratio: {type: number, minimum: 0, maximum: 1, x-unit: "1", description: "Mesh damping ratio ζ_m (default damping.mesh_ratio), 1."}
        clocking_deg: {type: number, minimum: -360, maximum: 360, default: 0.0, x-unit: "deg", description: "Mesh phasing: pinion (driver) rotation angle at t = 0 from the pinion position of angle 0 of its STE (tooth 1 as in the ste stage), in the drive sense, deg; multiplies the line at mesh order n by exp(i n z₁ φ) and the pinion shaft order j by exp(i j φ). Relevant where lines of several meshes coincide (idlers, split paths, planetary stages); see config/README.md, Mesh phasing."}
        slices:
          type: integer
          minimum: 1
          maximum: 50
          default: 1
          x-unit: "1"
          description: "Slices of the finite-element mesh element across the face width (Gauss points, each with its share of the mesh stiffness, damping and stiffness/STE lines; pipeline/fem/README.md): 1 = the single-point element k̄ DᵀD; ≥ 2 adds the tilting stiffness and the moment excitation at the mesh orders. With the analytic excitation of a spur or helical pair each slice gets its own stiffness and STE lines from the tooth contact's thin slices (helix sweep: the moving load centroid; lead crowning, helix slope and misalignment load the face unevenly; pipeline/excitation/face.py); bevel pairs and the table and synthetic excitations share the mesh's lines uniformly (k̄ b²/12, lead terms as separations), 1."
        misalignment:
          type: number
          x-unit: "m"
          description: "Synthetic and table excitation, slices ≥ 2: misalignment f_ma of the mesh element, separation difference between the +a₁ (driver axis vector; bevel: heel) and the −a₁ face end along the line of action, m (default 0). With the analytic excitation use excitation.misalignment."

  bearings:
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/name"}
    description: "Bearings by name, to ground or between two shafts."
    additionalProperties:
      type: object
      description: "One bearing: 6×6 stiffness and damping in the shaft's local frame."
      additionalProperties: false
      required: [shaft, station, stiffness]
      properties:
        shaft: {$ref: "#/$defs/name", description: "Name of the shaft."}
        station: {$ref: "#/$defs/station"}
        stiffness: {$ref: "#/$defs/stiffness_terms"}
        damping:
          $ref: "#/$defs/stiffness_terms"
          default: {}
        to:
          $ref: "#/$defs/station_ref"
          description: "Other shaft station for an inter-shaft bearing (instead of ground)."

  couplings:
    type: object
    default: {}
    propertyNames: {$ref: "#/$defs/name"}
    description: "Flexible couplings and splines: 6×6 springs between two shaft stations."
    additionalProperties:
      type: object
      description: "One coupling: a 6×6 spring between two stations."
      additionalProperties: false
      required: [shaft, station, to, stiffness]
      properties:
        shaft: {$ref: "#/$defs/name", description: "Name of the first shaft."}
        station: {$ref: "#/$defs/station"}
        to: {$ref: "#/$defs/station_ref", description: "The other shaft station."}
        stiffness: {$ref: "#/$defs/stiffness_terms"}
        damping:
          $ref: "#/$defs/stiffness_terms"
          default: {}

  inertias:
    type: object
    default: {}
    propertyNames: {$ref: "#/$defs/name"}
    description: "External inertias (engine, rotor, load) on the spin rotation of a node."
    additionalProperties:
      type: object
      description: "One external inertia."
      additionalProperties: false
      required: [shaft, station, polar_inertia]
      properties:
        shaft: {$ref: "#/$defs/name", description: "Name of a shaft."}
        station: {$ref: "#/$defs/station"}
        polar_inertia: {type: number, exclusiveMinimum: 0, x-unit: "kg·m²", description: "Polar inertia, kg·m²."}

  operating:
    type: object
    additionalProperties: false
    required: [input, output, torques, speeds_rpm]
    description: "Operating conditions."
    properties:
      input: {$ref: "#/$defs/station_ref", description: "Where the input torque enters."}
      output: {$ref: "#/$defs/station_ref", description: "Where the output reaction torque is taken."}
      rotation:
        type: string
        enum: [positive, negative]
        default: positive
        description: "Sense of rotation of the input shaft about its axis vector."
      torques:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
        x-unit: "N·m"
        description: "Input torques, N·m (one set of results per torque)."
      speeds_rpm:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/speed_block"}
        description: "Input-shaft speed blocks, rpm."

  ste:
    type: object
    additionalProperties: false
    default: {}
    description: "Settings of the ste and stiffness stages."
    properties:
      points_per_period:
        type: integer
        minimum: 8
        maximum: 4096
        default: 128
        x-unit: "1"
        description: "Pinion positions per mesh period, 1."
      relative_torque_step:
        type: number
        exclusiveMinimum: 0
        maximum: 0.25
        default: 0.02
        x-unit: "1"
        description: "ΔT/T of the central difference of eq. 5, 1."

  damping:
    type: object
    additionalProperties: false
    default: {}
    description: "Damping of the drive train."
    properties:
      modal_ratio: {type: number, minimum: 0, maximum: 1, default: 0.02, x-unit: "1", description: "Damping ratio added to the modes of the mean system up to the fit's band top (modal.max_frequency, default 2 × solver.harmonics × the highest mesh frequency at the sweep's top speed rounded up to a multiple of 1000 rpm, so that refining or extending a sweep within it refits nothing), on top of the bearing and mesh damping. The basis stage turns it, per torque, into physical internal damping per element group (stiffness-proportional β_g K_g for each shaft's elements, each mesh, each bearing or coupling, whose bearing share is bearing damping and part of the bearing loads; relative-mass α_s M̃_s for each shaft), non-negative least squares on the modes of the band; the fitted ratios and their spread are in the basis file and its log. 0: none, 1."}
      rayleigh_mass: {type: number, minimum: 0, default: 0.0, x-unit: "1/s", description: "Rayleigh α of α M; must stay 0: α M acts on the inertial ground, so the bearing loads would not balance the inertia of the train (refused with a config error), 1/s."}
      rayleigh_stiffness: {type: number, minimum: 0, default: 0.0, x-unit: "s", description: "Rayleigh β of β K̄, applied per element group (shaft elements, meshes, bearings and couplings): internal, and its bearing share β K_B is bearing damping, part of the bearing loads, s."}
      mesh_ratio: {type: number, minimum: 0, maximum: 1, default: 0.05, x-unit: "1", description: "Default mesh damping ratio ζ_m of c_m = 2 ζ_m √(k̄ m_eq) (internal: acts along the mesh), 1."}

  modal:
    type: object
    additionalProperties: false
    default: {}
    description: "Modal analysis settings."
    properties:
      max_frequency: {type: number, exclusiveMinimum: 0, x-unit: "Hz", description: "Highest natural frequency kept, Hz (default: 2 × the highest mesh harmonic of the sweep)."}
      num_modes: {type: integer, minimum: 1, x-unit: "1", description: "Number of modes kept (instead of max_frequency), 1."}
      harmonics: {type: integer, minimum: 1, maximum: 20, default: 3, x-unit: "1", description: "Mesh harmonics h = 1 … harmonics of the critical-speed table, 1."}
      track_energy_ratio: {type: number, minimum: 0, maximum: 1, default: 0.01, x-unit: "1", description: "The Campbell diagram tracks the modes that a mesh line h·fe_m (h = 1 … harmonics, input speeds of the sweep, each mode's frequency widened by its estimated gyroscopic shift and damping) can cross and whose mesh strain-energy ratio ρ_j,m in that mesh is at least this (docs/modes.md §2), projected on the basis modes up to at least 2 × the highest frequency they reach and further until their estimated truncation error is ≤ 1e-5; the critical-speed table lists their crossings. 0: every crossable mode, 1."}
      track_modes: {type: integer, minimum: 1, x-unit: "1", description: "Track the lowest this many modes instead of the track_energy_ratio selection (same basis rule), 1."}
      campbell_speeds_rpm:
        type: array
        items: {type: number, minimum: 0}
        x-unit: "rpm"
        description: "Input speeds of the Campbell diagram, rpm (default: 0 to 1.2 × the top sweep speed)."

  solver:
    type: object
    additionalProperties: false
    default: {}
    description: "Dynamic response solver."
    properties:
      method: {type: string, enum: [harmonic_balance, newmark, spectral_iteration], default: harmonic_balance, description: "Solver of the periodic response."}
      harmonics: {type: integer, minimum: 1, maximum: 64, default: 6, x-unit: "1", description: "Harmonics per mesh kept in the balance, 1."}
      shaft_harmonics: {type: integer, minimum: 0, maximum: 32, default: 3, x-unit: "1", description: "Shaft orders |j| ≤ J kept around every mesh line (sidebands n·fe ± j·f_shaft) for excitations over one pinion revolution (pitch errors, runout, tables with angle_span revolution); 0 leaves the fractional mesh orders out (the plain mesh lattice), 1."}
      gyroscopic: {type: boolean, default: true, description: "Include the gyroscopic terms of each shaft at its own speed."}
      reduction: {type: string, enum: [modal, direct], default: modal, description: "modal: modes of the mean system with a static residual correction, the model's physical damping projected on them; direct: sparse solves of the full dynamic stiffness, exact for any gyroscopic effect. Both use the same physical damping matrix of the model stage (damping.*), so they agree to the modal truncation error."}
      tolerance: {type: number, exclusiveMinimum: 0, default: 1.0e-10, x-unit: "1", description: "Relative tolerance of iterative solvers, 1."}
      steps_per_period: {type: integer, minimum: 50, maximum: 5000, default: 200, x-unit: "1", description: "newmark: time steps per period of the fastest mesh, 1."}
      richardson: {type: boolean, default: false, description: "newmark: run with steps_per_period and twice as many and extrapolate the lines (error O(dt^4)); the error estimate goes to the file's attributes."}

  cases:
    type: object
    default: {}
    propertyNames: {$ref: "#/$defs/name"}
    description: "Cases by name: overrides deep-merged onto the base study (mappings merge, lists replace)."
    additionalProperties: {type: object, description: "Overrides of any study key (not cases)."}

  spectra:
    type: object
    additionalProperties: false
    default: {}
    description: "Settings of the spectra stage."
    properties:
      n_dominant: {type: integer, minimum: 1, maximum: 100, default: 5, x-unit: "1", description: "Dominant lines listed per bearing and component, 1."}
      samples_per_cycle: {type: integer, minimum: 4, maximum: 256, default: 16, x-unit: "1", description: "Samples per cycle of the highest line in reconstructed time histories, 1."}
      max_samples: {type: integer, minimum: 64, maximum: 1000000, default: 4096, x-unit: "1", description: "Most samples of a reconstructed time history over the common period, 1."}
      merge_rtol: {type: number, exclusiveMinimum: 0, maximum: 1.0e-3, default: 1.0e-9, x-unit: "1", description: "Relative frequency tolerance for summing coincident lattice lines, 1."}
      time_histories_rpm:
        x-unit: "rpm"
        oneOf:
          - {type: string, enum: [all]}
          - {type: array, items: {type: number, minimum: 0}}
        default: []
        description: "Input speeds whose reconstructed time histories the spectra files store, rpm (a list, or all); a listed speed selects the computed speeds within 0.005 rpm of it. Any other history is synthesized exactly from the lines when read (the report does so at its reference speed)."

  export:
    type: object
    additionalProperties: false
    default: {}
    description: "Bearing-load export for housing models (CSV, NetCDF, Nastran; one file per format and speed block)."
    properties:
      speeds_rpm:
        x-unit: "rpm"
        oneOf:
          - {type: string, enum: [all]}
          - {type: array, items: {type: number, minimum: 0}}
        default: []
        description: "Input speeds exported, rpm (a list, or all); a listed speed selects the computed speeds within 0.005 rpm of it; a block with none writes no export file."

  report:
    type: object
    additionalProperties: false
    default: {}
    description: "What the report shows (pipeline/stages/report_view.py); an edit of any key but findings and noise_floor reruns the report alone."
    properties:
      speeds_rpm:
        x-unit: "rpm"
        oneOf:
          - {type: string, enum: [worst]}
          - {type: array, minItems: 1, items: {type: number, minimum: 0}}
        default: worst
        description: "Input speeds of the spectra, time histories and case comparison, rpm (a list, or worst: the speed of the case's worst finding, of the study's when the case has none among the findings); a listed speed must lie within a speed block of every case shown and selects the nearest computed speed, which the report names."
      torques:
        x-unit: "N·m"
        oneOf:
          - {type: string, enum: [all]}
          - {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
        default: all
        description: "Input torques shown, N·m (values of operating.torques, as their result labels read, or all): a list sets both the spectra and the torque × speed maps; all maps every torque and shows the spectra, order tracks and speed × frequency maps at the torque of the case's worst finding."
      cases:
        oneOf:
          - {type: string, enum: [all]}
          - {type: array, minItems: 1, items: {$ref: "#/$defs/name"}}
        default: all
        description: "Cases shown and compared, in this order (names, or all: by name); a study-wide key, the same in every case."
      reference_case:
        type: string
        default: ""
        description: "Case the others are compared against (empty: the first of cases); one of the cases shown; a study-wide key."
      bearings:
        oneOf:
          - {type: string, enum: [all]}
          - {type: array, minItems: 1, items: {$ref: "#/$defs/name"}}
        default: all
        description: "Bearings shown in the spectra, maps and comparison (names, or all)."
      components:
        type: array
        minItems: 1
        items: {type: string, enum: [Fx, Fy, Fz, Mx, My, Mz]}
        default: [Fx, Fy, Fz]
        description: "Bearing-load components shown."
      harmonics: {type: integer, minimum: 1, default: 3, x-unit: "1", description: "Mesh harmonics shown, 1."}
      findings: {type: integer, minimum: 1, default: 10, x-unit: "1", description: "Number of worst lines listed in the findings (the findings section at the top of the report, results/report/findings.nc and .csv): the peaks over speed and torque of each case, bearing, component and order, ranked by level, 1."}
      noise_floor: {type: number, minimum: 0, exclusiveMaximum: 1, default: 1.0e-6, x-unit: "1", description: "Noise floor relative to the largest dynamic line of the same signal (a bearing's force or moment vector at one case, torque and speed); lines below it are round-off, left out of the findings and their overall levels, 1."}
