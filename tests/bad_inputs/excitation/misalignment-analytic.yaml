# a mesh-level misalignment with the analytic excitation (it belongs in the excitation block)
expect:
  path: meshes.spur.misalignment
  reason: "give the misalignment as meshes.spur.excitation.misalignment"
set:
  cases.designed.meshes.spur.misalignment: 1.0e-5
