# a top-level key misspelt
expect:
  path: meshs
  reason: ["unknown key 'meshs'", "did you mean 'meshes'?"]
set:
  meshs: {}
