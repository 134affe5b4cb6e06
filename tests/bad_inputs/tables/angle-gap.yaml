# an STE table with three angles missing at one torque level
expect:
  path: meshes.bevel.excitation.file
  reason:
  - line
  - gap of
  - add the missing rows
files:
  t.csv: |
    torque_Nm,pinion_angle_deg,ste_m
    1000,0,1e-05
    1000,1.95652,1.01e-05
    1000,9.78261,1.05e-05
    1000,11.7391,1.06e-05
    1000,13.6957,1.07e-05
    2200,0,2.2e-05
    2200,1.95652,2.222e-05
    2200,3.91304,2.244e-05
    2200,5.86957,2.266e-05
    2200,7.82609,2.288e-05
    2200,9.78261,2.31e-05
    2200,11.7391,2.332e-05
    2200,13.6957,2.354e-05
set:
  meshes.bevel.excitation:
    method: table
    file: t.csv
delete:
- cases.*.meshes.bevel
