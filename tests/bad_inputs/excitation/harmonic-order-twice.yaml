# one harmonic order given twice in a synthetic excitation
expect:
  path: meshes.spur.excitation.harmonics
  reason: ["each order may appear once", "order(s) [1]"]
set:
  cases.realistic.meshes.spur.excitation.harmonics.1.order: 1
