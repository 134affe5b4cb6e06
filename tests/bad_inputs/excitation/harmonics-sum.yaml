# synthetic harmonics whose amplitudes sum past 1
expect:
  path: meshes.bevel.excitation.harmonics
  reason: [sum to, "scale them by 0.931"]
set:
  cases.realistic.meshes.bevel.excitation.harmonics.0.amplitude: 0.9
