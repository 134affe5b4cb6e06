# a bearing key misspelt (stiffnes)
expect:
  path: "bearings.B1.stiffnes"
  reason: ["did you mean 'stiffness'?"]
rename:
  bearings.B1.stiffness: stiffnes
