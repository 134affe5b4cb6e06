# a mesh damping ratio in per cent
expect:
  path: "meshes.spur.damping_ratio"
  reason: ["looks like %", "write 0.05"]
set:
  meshes.spur.damping_ratio: 5
