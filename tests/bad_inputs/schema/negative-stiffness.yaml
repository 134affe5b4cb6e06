# a negative mesh stiffness
expect:
  path: meshes.spur.excitation.mean_stiffness
  reason: must be > 0
set:
  meshes.spur.excitation.mean_stiffness: -1.0
