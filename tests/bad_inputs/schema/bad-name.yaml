# a mesh name with a slash
expect:
  path: meshes
  reason: must be a name
rename:
  meshes.spur: bad/name
