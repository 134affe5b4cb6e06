# a bearing stiffness of .inf (meant rigid)
expect:
  path: "bearings.B1.stiffness.radial"
  reason: ["must be a finite number"]
set:
  bearings.B1.stiffness.radial: .inf
