# Edge-of-machine load study (benchmarks/bench_load.py): examples/large/study.yaml with 5
# torques and one 2,000-speed block (1,000-4,000 rpm); nothing else changed.
study:
  name: large-series-train-8-edge
  description: 'Edge-of-machine load study: examples/large/study.yaml with 5 torques
    and one 2,000-speed block (benchmarks/bench_load.py)'
materials:
  steel:
    youngs_modulus: 206000000000.0
    poisson_ratio: 0.3
    density: 7850.0
shafts:
  s00:
    material: steel
    axis:
    - 1.0
    - 0.0
    - 0.0
    origin:
    - 0.0
    - 0.0
    - 0.0
    sections:
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    - length: 0.18
      outer_diameter: 0.055
      inner_diameter: 0.025
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    max_element_length: 0.003333333333333333
  s01:
    material: steel
    axis:
    - 1.0
    - 0.0
    - 0.0
    origin:
    - 0.0
    - 0.07794228634059948
    - 0.04499999999999999
    sections:
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    - length: 0.18
      outer_diameter: 0.055
      inner_diameter: 0.025
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    max_element_length: 0.003333333333333333
  s02:
    material: steel
    axis:
    - 1.0
    - 0.0
    - 0.0
    origin:
    - 0.0
    - 0.15056489958621183
    - 0.0030713146933916274
    sections:
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    - length: 0.18
      outer_diameter: 0.055
      inner_diameter: 0.025
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    max_element_length: 0.003333333333333333
  s03:
    material: steel
    axis:
    - 1.0
    - 0.0
    - 0.0
    origin:
    - 0.0
    - 0.25578698614602113
    - 0.06382131469339161
    sections:
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    - length: 0.18
      outer_diameter: 0.055
      inner_diameter: 0.025
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    max_element_length: 0.003333333333333333
  s04:
    material: steel
    axis:
    - 1.0
    - 0.0
    - 0.0
    origin:
    - 0.0
    - 0.3284095993916335
    - 0.021892629386783248
    sections:
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    - length: 0.18
      outer_diameter: 0.055
      inner_diameter: 0.025
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    max_element_length: 0.003333333333333333
  s05:
    material: steel
    axis:
    - 1.0
    - 0.0
    - 0.0
    origin:
    - 0.0
    - 0.4336316859514428
    - 0.08264262938678324
    sections:
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    - length: 0.18
      outer_diameter: 0.055
      inner_diameter: 0.025
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    max_element_length: 0.003333333333333333
  s06:
    material: steel
    axis:
    - 1.0
    - 0.0
    - 0.0
    origin:
    - 0.0
    - 0.5062542991970551
    - 0.040713944080174876
    sections:
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    - length: 0.18
      outer_diameter: 0.055
      inner_diameter: 0.025
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    max_element_length: 0.003333333333333333
  s07:
    material: steel
    axis:
    - 1.0
    - 0.0
    - 0.0
    origin:
    - 0.0
    - 0.6114763857568644
    - 0.10146394408017487
    sections:
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    - length: 0.18
      outer_diameter: 0.055
      inner_diameter: 0.025
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    max_element_length: 0.003333333333333333
  s08:
    material: steel
    axis:
    - 1.0
    - 0.0
    - 0.0
    origin:
    - 0.0
    - 0.6840989990024767
    - 0.0595352587735665
    sections:
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    - length: 0.18
      outer_diameter: 0.055
      inner_diameter: 0.025
    - length: 0.06
      outer_diameter: 0.045
      inner_diameter: 0.02
    max_element_length: 0.003333333333333333
  engine_shaft:
    material: steel
    axis:
    - 1.0
    - 0.0
    - 0.0
    origin:
    - -0.2
    - 0.0
    - 0.0
    sections:
    - length: 0.2
      outer_diameter: 0.04
      inner_diameter: 0.025
    max_element_length: 0.0044444444444444444
  rotor_shaft:
    material: steel
    axis:
    - 1.0
    - 0.0
    - 0.0
    origin:
    - 0.3
    - 0.6840989990024767
    - 0.0595352587735665
    sections:
    - length: 0.2
      outer_diameter: 0.04
      inner_diameter: 0.025
    max_element_length: 0.0044444444444444444
gears:
  g00_driver:
    shaft: s00
    station: 0.1
    kind: spur
    teeth: 24
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
  g00_driven:
    shaft: s01
    station: 0.1
    kind: spur
    teeth: 36
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
  g01_driver:
    shaft: s01
    station: 0.2
    kind: helical
    teeth: 24
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
    helix_angle_deg: 15.0
    hand: right
  g01_driven:
    shaft: s02
    station: 0.2
    kind: helical
    teeth: 30
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
    helix_angle_deg: 15.0
    hand: left
  g02_driver:
    shaft: s02
    station: 0.1
    kind: spur
    teeth: 45
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
  g02_driven:
    shaft: s03
    station: 0.1
    kind: spur
    teeth: 36
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
  g03_driver:
    shaft: s03
    station: 0.2
    kind: helical
    teeth: 24
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
    helix_angle_deg: 15.0
    hand: right
  g03_driven:
    shaft: s04
    station: 0.2
    kind: helical
    teeth: 30
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
    helix_angle_deg: 15.0
    hand: left
  g04_driver:
    shaft: s04
    station: 0.1
    kind: spur
    teeth: 45
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
  g04_driven:
    shaft: s05
    station: 0.1
    kind: spur
    teeth: 36
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
  g05_driver:
    shaft: s05
    station: 0.2
    kind: helical
    teeth: 24
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
    helix_angle_deg: 15.0
    hand: right
  g05_driven:
    shaft: s06
    station: 0.2
    kind: helical
    teeth: 30
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
    helix_angle_deg: 15.0
    hand: left
  g06_driver:
    shaft: s06
    station: 0.1
    kind: spur
    teeth: 45
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
  g06_driven:
    shaft: s07
    station: 0.1
    kind: spur
    teeth: 36
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
  g07_driver:
    shaft: s07
    station: 0.2
    kind: helical
    teeth: 24
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
    helix_angle_deg: 15.0
    hand: right
  g07_driven:
    shaft: s08
    station: 0.2
    kind: helical
    teeth: 30
    module: 0.003
    face_width: 0.03
    pressure_angle_deg: 20.0
    bore_diameter: 0.05
    material: steel
    helix_angle_deg: 15.0
    hand: left
meshes:
  m00:
    driver: g00_driver
    driven: g00_driven
    excitation:
      method: synthetic
      mean_stiffness: 600000000.0
      harmonics:
      - order: 1
        amplitude: 0.1
  m01:
    driver: g01_driver
    driven: g01_driven
    excitation:
      method: synthetic
      mean_stiffness: 600000000.0
      harmonics:
      - order: 1
        amplitude: 0.1
  m02:
    driver: g02_driver
    driven: g02_driven
    excitation:
      method: synthetic
      mean_stiffness: 600000000.0
      harmonics:
      - order: 1
        amplitude: 0.1
  m03:
    driver: g03_driver
    driven: g03_driven
    excitation:
      method: synthetic
      mean_stiffness: 600000000.0
      harmonics:
      - order: 1
        amplitude: 0.1
  m04:
    driver: g04_driver
    driven: g04_driven
    excitation:
      method: synthetic
      mean_stiffness: 600000000.0
      harmonics:
      - order: 1
        amplitude: 0.1
  m05:
    driver: g05_driver
    driven: g05_driven
    excitation:
      method: synthetic
      mean_stiffness: 600000000.0
      harmonics:
      - order: 1
        amplitude: 0.1
  m06:
    driver: g06_driver
    driven: g06_driven
    excitation:
      method: synthetic
      mean_stiffness: 600000000.0
      harmonics:
      - order: 1
        amplitude: 0.1
  m07:
    driver: g07_driver
    driven: g07_driven
    excitation:
      method: synthetic
      mean_stiffness: 600000000.0
      harmonics:
      - order: 1
        amplitude: 0.1
bearings:
  B00a:
    shaft: s00
    station: 0.03
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
      axial: 200000000.0
    damping:
      radial: 1000.0
      axial: 500.0
  B00b:
    shaft: s00
    station: 0.27
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
    damping:
      radial: 1000.0
  B01a:
    shaft: s01
    station: 0.03
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
      axial: 200000000.0
    damping:
      radial: 1000.0
      axial: 500.0
  B01b:
    shaft: s01
    station: 0.27
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
    damping:
      radial: 1000.0
  B02a:
    shaft: s02
    station: 0.03
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
      axial: 200000000.0
    damping:
      radial: 1000.0
      axial: 500.0
  B02b:
    shaft: s02
    station: 0.27
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
    damping:
      radial: 1000.0
  B03a:
    shaft: s03
    station: 0.03
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
      axial: 200000000.0
    damping:
      radial: 1000.0
      axial: 500.0
  B03b:
    shaft: s03
    station: 0.27
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
    damping:
      radial: 1000.0
  B04a:
    shaft: s04
    station: 0.03
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
      axial: 200000000.0
    damping:
      radial: 1000.0
      axial: 500.0
  B04b:
    shaft: s04
    station: 0.27
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
    damping:
      radial: 1000.0
  B05a:
    shaft: s05
    station: 0.03
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
      axial: 200000000.0
    damping:
      radial: 1000.0
      axial: 500.0
  B05b:
    shaft: s05
    station: 0.27
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
    damping:
      radial: 1000.0
  B06a:
    shaft: s06
    station: 0.03
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
      axial: 200000000.0
    damping:
      radial: 1000.0
      axial: 500.0
  B06b:
    shaft: s06
    station: 0.27
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
    damping:
      radial: 1000.0
  B07a:
    shaft: s07
    station: 0.03
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
      axial: 200000000.0
    damping:
      radial: 1000.0
      axial: 500.0
  B07b:
    shaft: s07
    station: 0.27
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
    damping:
      radial: 1000.0
  B08a:
    shaft: s08
    station: 0.03
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
      axial: 200000000.0
    damping:
      radial: 1000.0
      axial: 500.0
  B08b:
    shaft: s08
    station: 0.27
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
    damping:
      radial: 1000.0
  B_engine_shaft_a:
    shaft: engine_shaft
    station: 0.03
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
      axial: 200000000.0
    damping:
      radial: 1000.0
      axial: 500.0
  B_engine_shaft_b:
    shaft: engine_shaft
    station: 0.17
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
    damping:
      radial: 1000.0
  B_rotor_shaft_a:
    shaft: rotor_shaft
    station: 0.03
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
      axial: 200000000.0
    damping:
      radial: 1000.0
      axial: 500.0
  B_rotor_shaft_b:
    shaft: rotor_shaft
    station: 0.17
    stiffness:
      radial: 300000000.0
      tilt: 10000.0
    damping:
      radial: 1000.0
couplings:
  C_engine_shaft:
    shaft: engine_shaft
    station: 0.2
    to:
      shaft: s00
      station: 0.0
    stiffness:
      radial: 100000000.0
      axial: 100000000.0
      tilt: 100000.0
      torsion: 200000.0
  C_rotor_shaft:
    shaft: rotor_shaft
    station: 0.0
    to:
      shaft: s08
      station: 0.3
    stiffness:
      radial: 100000000.0
      axial: 100000000.0
      tilt: 100000.0
      torsion: 200000.0
inertias:
  engine:
    shaft: engine_shaft
    station: 0.0
    polar_inertia: 0.05
  load:
    shaft: rotor_shaft
    station: 0.2
    polar_inertia: 0.5
operating:
  input:
    shaft: s00
    station: 0.0
  output:
    shaft: s08
    station: 0.3
  rotation: positive
  torques:
  - 200.0
  - 300.0
  - 400.0
  - 500.0
  - 600.0
  speeds_rpm:
  - name: sweep
    start: 1000.0
    stop: 4000.0
    num: 2000
ste:
  points_per_period: 32
damping:
  modal_ratio: 0.02
  mesh_ratio: 0.05
solver:
  method: spectral_iteration
  harmonics: 1
report:
  bearings:
  - B00a
  - B08a
  harmonics: 1
