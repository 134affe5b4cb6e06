# the table method chosen without a file
expect:
  path: meshes.bevel.excitation.file
  reason: ["method table needs a file", "relative to the study folder"]
set:
  meshes.bevel.excitation: {method: table}
delete:
- cases.*.meshes.bevel
