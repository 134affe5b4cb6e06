# an STE table file name that does not exist in the study folder
expect:
  path: meshes.bevel.excitation.file
  reason:
  - no such file
  - relative to the study
set:
  meshes.bevel.excitation:
    method: table
    file: none.csv
delete:
- cases.*.meshes.bevel
