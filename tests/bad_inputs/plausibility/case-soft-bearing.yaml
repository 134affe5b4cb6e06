# a bearing stiffness in N/mm in a case
expect:
  path: "bearings.B2.stiffness.axial"
  reason: ["unusual for a bearing stiffness", "write 1e+08"]
  warning: true
set:
  cases.optimal.bearings: {B2: {stiffness: {axial: 1.0e+5}}}
