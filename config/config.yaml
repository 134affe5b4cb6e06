# Default study: the input stage of a medium-helicopter main gearbox (MGB), after section 5 of
# Study and simulation of helicopter gearboxes noise (docs/README.md §1): 3 shafts,
# 8 bearings (B1–B8), one spur pair and one spiral-bevel pair. Rationale and sources of the
# numbers: config/README.md, section "The default study".
#
# Housing frame: X along the input shaft (forward), Z vertical (up), Y = Z × X.
# SI units (m, kg, s, N, N·m, Pa, N/m); angles in degrees (_deg), speeds in rpm (_rpm).

study:
  name: mgb-input-stage
  description: >
    Medium-helicopter MGB input stage: engine input shaft with a spur pinion, intermediate
    shaft with the spur wheel and a spiral-bevel pinion, vertical output shaft with the bevel
    wheel. Paper section 5: case optimal (pure-sine stiffness) against case realistic.

materials:
  steel:                       # case-carburised gear steel (AISI 9310 / 16NCD13 class)
    youngs_modulus: 2.06e+11
    poisson_ratio: 0.3
    density: 7850.0

shafts:
  input:
    material: steel
    axis: [1.0, 0.0, 0.0]
    origin: [0.0, 0.0, 0.0]
    sections:
      - {length: 0.08, outer_diameter: 0.045, inner_diameter: 0.025}
      - {length: 0.14, outer_diameter: 0.055, inner_diameter: 0.030}
      - {length: 0.08, outer_diameter: 0.045, inner_diameter: 0.025}
    max_element_length: 0.02
  intermediate:
    material: steel
    axis: [1.0, 0.0, 0.0]
    origin: [0.03, 0.168, 0.0]
    sections:
      - {length: 0.05, outer_diameter: 0.050, inner_diameter: 0.030}
      - {length: 0.20, outer_diameter: 0.060, inner_diameter: 0.035}
      - {length: 0.05, outer_diameter: 0.050, inner_diameter: 0.030}
    max_element_length: 0.02
  output:
    material: steel
    axis: [0.0, 0.0, 1.0]
    origin: [-0.0994, 0.168, -0.05]
    sections:
      - {length: 0.20, outer_diameter: 0.090, inner_diameter: 0.060}
      - {length: 0.25, outer_diameter: 0.080, inner_diameter: 0.060}
    max_element_length: 0.025

gears:
  spur_pinion:
    shaft: input
    station: 0.15
    kind: spur
    teeth: 31
    module: 0.0035
    face_width: 0.040
    pressure_angle_deg: 20.0
    bore_diameter: 0.045
    material: steel
  spur_wheel:
    shaft: intermediate
    station: 0.12
    kind: spur
    teeth: 65
    module: 0.0035
    face_width: 0.040
    pressure_angle_deg: 20.0
    bore_diameter: 0.060
    material: steel
  bevel_pinion:
    shaft: intermediate
    station: 0.03
    kind: spiral_bevel
    teeth: 23
    module: 0.005
    face_width: 0.038
    pressure_angle_deg: 20.0
    spiral_angle_deg: 30.0
    hand: left
    bore_diameter: 0.045
    material: steel
  bevel_wheel:
    shaft: output
    station: 0.1016
    kind: spiral_bevel
    teeth: 71
    module: 0.005
    face_width: 0.038
    pressure_angle_deg: 20.0
    spiral_angle_deg: 30.0
    hand: right
    bore_diameter: 0.090
    material: steel

meshes:
  spur:
    driver: spur_pinion
    driven: spur_wheel
    excitation:
      method: synthetic
      mean_stiffness: 8.0e+8    # ISO 6336-1 method C: c_γ ≈ 20 N/(mm·µm) × b = 40 mm
      harmonics: [{order: 1, amplitude: 0.1}]
  bevel:
    driver: bevel_pinion
    driven: bevel_wheel
    excitation:
      method: synthetic
      mean_stiffness: 7.0e+8    # c_γ ≈ 20 N/(mm·µm) × b = 38 mm, less ~8 % for the bevel
      harmonics: [{order: 1, amplitude: 0.1}]

bearings:
  B1: {shaft: input, station: 0.04,                 # cylindrical roller, engine side
       stiffness: {radial: 2.0e+8, tilt: 1.0e+4}, damping: {radial: 1.0e+3}}
  B2: {shaft: input, station: 0.26,                 # deep-groove ball, locates the shaft
       stiffness: {radial: 1.5e+8, axial: 1.0e+8, tilt: 1.0e+4}, damping: {radial: 1.0e+3, axial: 5.0e+2}}
  B3: {shaft: intermediate, station: 0.28,          # cylindrical roller, far end
       stiffness: {radial: 3.0e+8, tilt: 1.0e+4}, damping: {radial: 1.0e+3}}
  B4: {shaft: intermediate, station: 0.18,          # cylindrical roller beside the spur wheel
       stiffness: {radial: 4.0e+8, tilt: 2.0e+4}, damping: {radial: 1.0e+3}}
  B5: {shaft: intermediate, station: 0.075,         # duplex ball between bevel pinion and spur wheel
       stiffness: {radial: 4.0e+8, axial: 2.0e+8, tilt: 2.0e+5}, damping: {radial: 1.5e+3, axial: 8.0e+2}}
  B6: {shaft: output, station: 0.02,                # cylindrical roller under the bevel wheel
       stiffness: {radial: 5.0e+8, tilt: 2.0e+4}, damping: {radial: 1.5e+3}}
  B7: {shaft: output, station: 0.17,                # duplex ball above the bevel wheel
       stiffness: {radial: 6.0e+8, axial: 3.0e+8, tilt: 5.0e+5}, damping: {radial: 1.5e+3, axial: 1.0e+3}}
  B8: {shaft: output, station: 0.42,                # cylindrical roller at the top
       stiffness: {radial: 3.0e+8, tilt: 1.0e+4}, damping: {radial: 1.0e+3}}

inertias:
  engine: {shaft: input, station: 0.0, polar_inertia: 0.05}     # free turbine + drive shaft
  load: {shaft: output, station: 0.45, polar_inertia: 2.0}      # downstream stages and rotor, reflected

operating:
  input: {shaft: input, station: 0.0}
  output: {shaft: output, station: 0.45}
  rotation: positive
  torques: [500.0, 750.0, 955.0]          # 955 N·m ≈ 600 kW at 6000 rpm (max continuous)
  speeds_rpm:
    # 20 rpm steps: every critical speed of the modes stage's table in the sweep lies within
    # 10 rpm of a computed speed (tests/test_modes_stage.py)
    - {name: approach, start: 4000.0, stop: 5680.0, num: 85}
    - {name: nominal, start: 5700.0, stop: 6300.0, num: 31}

ste:
  points_per_period: 128
  relative_torque_step: 0.02

damping:
  modal_ratio: 0.02
  mesh_ratio: 0.05

solver:
  method: harmonic_balance
  harmonics: 6

export:                        # bearing loads for housing models at the report's reference speed
  speeds_rpm: [6000.0]         # (a list of rpm, or all: one file per format and speed block)

report:
  bearings: all
  components: [Fx, Fy, Fz]
  harmonics: 3

cases:
  optimal:          # paper case 1: k_i(t) = k̄_i (1 + 0.1 sin(2π fe_i t)) on both meshes
    meshes:
      spur: {excitation: {harmonics: [{order: 1, amplitude: 0.1}]}}
      bevel: {excitation: {harmonics: [{order: 1, amplitude: 0.1}]}}
  realistic:        # paper case 2: sums of sine harmonics, fluctuation doubled on the bevel pair
    meshes:
      spur:
        excitation:
          harmonics:
            - {order: 1, amplitude: 0.10}
            - {order: 2, amplitude: 0.04, phase_deg: 30.0}
            - {order: 3, amplitude: 0.02, phase_deg: 60.0}
      bevel:
        excitation:
          harmonics:
            - {order: 1, amplitude: 0.20}
            - {order: 2, amplitude: 0.08, phase_deg: 30.0}
            - {order: 3, amplitude: 0.04, phase_deg: 60.0}
  designed:         # computed tooth contact (analytic STE) of both pairs, with their micro-geometry
    meshes:
      spur:
        excitation:
          method: analytic
          modifications:    # long linear tip relief on both gears, sized for the design load;
            # pinion runout 5 µm along the line of action (F_r = 10 µm, about ISO 1328-2 grade 4
            # at d = 108 mm, m = 3.5 mm): once-per-revolution sidebands fe1 ± k·f_input
            driver: {tip_relief: 5.0e-5, tip_relief_length: 6.0e-3, runout: 5.0e-6}
            driven: {tip_relief: 5.0e-5, tip_relief_length: 6.0e-3}
      bevel:
        excitation:
          method: analytic  # virtual cylindrical pair at the mean point (early-design estimate)
          slices: 20
          modifications:
            driver: {lead_crowning: 1.0e-5}
