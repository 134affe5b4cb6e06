# too few STE points per mesh period for the highest harmonic
expect:
  path: ste.points_per_period
  reason: [too few for harmonic order 5, "set ste.points_per_period: 16"]
set:
  ste.points_per_period: 8
  cases.realistic.meshes.spur.excitation.harmonics.3:
    order: 5
    amplitude: 0.01
