# synthetic harmonics whose amplitudes sum past 1
expect:
  path: meshes.bevel.excitation.harmonics
  reason: sum to
set:
  cases.realistic.meshes.bevel.excitation.harmonics.0.amplitude: 0.9
