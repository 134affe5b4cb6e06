# a mesh whose driven gear is its driver
expect:
  path: meshes.spur.driven
  reason: ["cannot mesh with itself", "'spur_wheel'"]
set:
  meshes.spur.driven: spur_pinion
