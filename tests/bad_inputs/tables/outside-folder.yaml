# an STE table taken from outside the study folder
expect:
  path: meshes.bevel.excitation.file
  reason:
  - outside the study folder
  - copy it into the study folder
  - '''t.csv'''
set:
  meshes.bevel.excitation:
    method: table
    file: ../t.csv
delete:
- cases.*.meshes.bevel
files:
  ../t.csv: |
    torque_Nm,pinion_angle_deg,ste_m
    1000,0,1e-05
    1000,1.95652,1.01e-05
    1000,3.91304,1.02e-05
    1000,5.86957,1.03e-05
    1000,7.82609,1.04e-05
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
