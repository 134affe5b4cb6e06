# the spur wheel also named as the bevel mesh's driver (a name taken from the other mesh)
expect:
  path: meshes.bevel.driver
  reason: ["a spur gear (it is also in mesh(es) ['spur']) cannot mesh with a spiral_bevel gear", "'bevel_pinion'"]
set:
  meshes.bevel.driver: spur_wheel
