# a bevel mesh driven from the output
expect:
  path: meshes.bevel.driver
  reason: not driven from the input
set:
  meshes.bevel.driver: bevel_wheel
  meshes.bevel.driven: bevel_pinion
