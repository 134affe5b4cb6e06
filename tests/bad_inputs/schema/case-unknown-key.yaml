# a key of another excitation method in a case
expect:
  path: meshes.spur.excitation
  reason: do not belong to method 'synthetic'
set:
  cases.optimal.meshes.spur.excitation.amplitude: 0.1
