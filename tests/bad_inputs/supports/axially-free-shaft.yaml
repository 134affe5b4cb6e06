# the only axial support of the output shaft removed
expect:
  path: bearings
  reason: ["shaft 'output' is free in axial translation", "add a bearing on shaft 'output' with axial stiffness (stiffness.axial, N/m)", "['B6', 'B7', 'B8']"]
set:
  bearings.B7.stiffness.axial: 0.0
