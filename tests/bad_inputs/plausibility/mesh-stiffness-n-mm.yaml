# a mesh stiffness in N/mm
expect:
  path: "meshes.spur.excitation.mean_stiffness"
  reason: ["unusual for a mesh stiffness", "looks like N/mm", "write 8e+08"]
  warning: true
set:
  meshes.spur.excitation.mean_stiffness: 8.0e+5
