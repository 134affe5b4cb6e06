# the input torques in kN·m
expect:
  path: "operating.torques[0]"
  reason: ["unusual for an input torque", "looks like kN·m", "write 500"]
  warning: true
set:
  operating.torques: [0.5, 0.75, 0.955]
  report.torques: all
