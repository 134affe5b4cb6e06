# an empty STE table file
expect:
  path: meshes.bevel.excitation.file
  reason:
  - empty file
  - write the header
files:
  t.csv: ''
set:
  meshes.bevel.excitation:
    method: table
    file: t.csv
delete:
- cases.*.meshes.bevel
