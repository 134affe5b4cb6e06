# a mesh naming a gear that does not exist
expect:
  path: meshes.spur.driver
  reason: no gear of that name
set:
  meshes.spur.driver: nope
