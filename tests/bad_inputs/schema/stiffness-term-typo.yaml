# a bearing stiffness term misspelt (radail)
expect:
  path: "bearings.B1.stiffness.radail"
  reason: ["did you mean 'radial'"]
rename:
  bearings.B1.stiffness.radial: radail
