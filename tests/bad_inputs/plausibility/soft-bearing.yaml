# a bearing stiffness in N/mm (2e5 N/m is very soft for a helicopter bearing)
expect:
  path: "bearings.B1.stiffness.radial"
  reason: ["unusual for a bearing stiffness", "looks like N/mm", "write 2e+08"]
  warning: true
set:
  bearings.B1.stiffness.radial: 2.0e+5
