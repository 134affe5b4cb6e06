# every bearing of the output shaft deleted
expect:
  path: bearings
  reason: ["shaft 'output' has no bearing", "add a bearing on shaft 'output' with radial, axial and tilt stiffness"]
delete:
- bearings.B6
- bearings.B7
- bearings.B8
