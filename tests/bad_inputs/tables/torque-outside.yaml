# input torques outside the STE table's torque range
expect:
  path: operating.torques
  reason: outside the table range
files:
  t.csv:
    linear_table:
      teeth: 23
      torques:
      - 800.0
      - 1600.0
set:
  meshes.bevel.excitation:
    method: table
    file: t.csv
delete:
- cases.*.meshes.bevel
