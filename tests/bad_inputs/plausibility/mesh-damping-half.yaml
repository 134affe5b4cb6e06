# a mesh damping ratio of 0.5 (0.5 % meant)
expect:
  path: "damping.mesh_ratio"
  reason: ["unusual for a damping ratio", "looks like %", "write 0.005"]
  warning: true
set:
  damping.mesh_ratio: 0.5
