# an STE table given by an absolute path outside the study folder
expect:
  path: meshes.bevel.excitation.file
  reason:
  - outside the study folder
  - '''ste-elsewhere.csv'''
set:
  meshes.bevel.excitation:
    method: table
    file: /tmp/ste-elsewhere.csv
delete:
- cases.*.meshes.bevel
