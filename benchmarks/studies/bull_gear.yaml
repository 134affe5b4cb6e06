# Benchmark study (benchmarks/bench_campbell.py): a two-shaft geared rotor of the integrally
# geared compressor kind, a 328-tooth bull gear on the motor shaft driving a 31-tooth pinion
# shaft (ratio 10.58, about 30,000 rpm at the top speed). About 560 DoFs; the third harmonic of
# the mesh frequency reaches 49 kHz at the top of the sweep (328 × 2850 / 60 × 3 × 1.05).
study:
  name: bull-gear-campbell
  description: >
    Two-shaft geared rotor with a 328-tooth bull gear: benchmark of the modes stage's
    Campbell diagram (50 speeds) against ROSS run_campbell.

materials:
  steel: {youngs_modulus: 2.06e+11, poisson_ratio: 0.3, density: 7850.0}

shafts:
  bull:
    material: steel
    axis: [1.0, 0.0, 0.0]
    origin: [0.0, 0.0, 0.0]
    sections:
      - {length: 0.25, outer_diameter: 0.160}
      - {length: 0.30, outer_diameter: 0.220}
      - {length: 0.25, outer_diameter: 0.160}
    max_element_length: 0.02
  pinion:
    material: steel
    axis: [1.0, 0.0, 0.0]
    origin: [0.17, 0.5385, 0.0]
    sections:
      - {length: 0.12, outer_diameter: 0.070}
      - {length: 0.22, outer_diameter: 0.075}
      - {length: 0.16, outer_diameter: 0.070}
    max_element_length: 0.01

gears:
  bull_gear:
    shaft: bull
    station: 0.40
    kind: spur
    teeth: 328
    module: 0.003
    face_width: 0.080
    pressure_angle_deg: 20.0
    bore_diameter: 0.220
    material: steel
  pinion_gear:
    shaft: pinion
    station: 0.23
    kind: spur
    teeth: 31
    module: 0.003
    face_width: 0.080
    pressure_angle_deg: 20.0
    bore_diameter: 0.075
    material: steel

meshes:
  stage1:
    driver: bull_gear
    driven: pinion_gear
    excitation:
      method: synthetic
      mean_stiffness: 1.6e+9    # c_γ ≈ 20 N/(mm·µm) × b = 80 mm
      harmonics: [{order: 1, amplitude: 0.1}]

bearings:
  B1: {shaft: bull, station: 0.10, stiffness: {radial: 1.0e+9, tilt: 1.0e+5},
       damping: {radial: 5.0e+3}}
  B2: {shaft: bull, station: 0.70, stiffness: {radial: 1.0e+9, axial: 5.0e+8, tilt: 1.0e+5},
       damping: {radial: 5.0e+3, axial: 2.0e+3}}
  B3: {shaft: pinion, station: 0.06, stiffness: {radial: 4.0e+8, tilt: 1.0e+4},
       damping: {radial: 2.0e+3}}
  B4: {shaft: pinion, station: 0.40, stiffness: {radial: 4.0e+8, axial: 2.0e+8, tilt: 1.0e+4},
       damping: {radial: 2.0e+3, axial: 1.0e+3}}

inertias:
  motor: {shaft: bull, station: 0.0, polar_inertia: 20.0}
  impeller: {shaft: pinion, station: 0.50, polar_inertia: 0.05}

operating:
  input: {shaft: bull, station: 0.0}
  output: {shaft: pinion, station: 0.50}
  rotation: positive
  torques: [20000.0]
  speeds_rpm:
    - {name: run, start: 2000.0, stop: 2850.0, num: 18}

ste:
  points_per_period: 64
  relative_torque_step: 0.02

damping:
  modal_ratio: 0.02
  mesh_ratio: 0.05

solver:
  method: harmonic_balance
  harmonics: 6

modal:
  harmonics: 3

cases:
  base: {}
