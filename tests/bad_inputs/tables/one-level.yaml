# an STE table with a single torque level
expect:
  path: meshes.bevel.excitation.file
  reason: at least two torque levels
files:
  t.csv:
    linear_table:
      teeth: 23
      torques:
      - 800.0
set:
  meshes.bevel.excitation:
    method: table
    file: t.csv
delete:
- cases.*.meshes.bevel
