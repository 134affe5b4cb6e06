# the synthetic method without its mean stiffness
expect:
  path: meshes.spur.excitation.mean_stiffness
  reason: ["needs mean_stiffness (N/m)", "8e+08 N/m"]
delete:
- meshes.spur.excitation.mean_stiffness
