# a mesh stiffness in N/µm
expect:
  path: "meshes.spur.excitation.mean_stiffness"
  reason: ["not a mesh stiffness", "looks like N/µm", "write 8e+08"]
set:
  meshes.spur.excitation.mean_stiffness: 800
