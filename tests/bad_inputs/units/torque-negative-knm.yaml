# a negative torque (the coast flank meant)
expect:
  path: "operating.torques[0]"
  reason: ["must be > 0 N·m"]
set:
  operating.torques: [-0.5]
