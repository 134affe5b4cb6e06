# a negative input torque
expect:
  path: operating.torques[0]
  reason: must be > 0
set:
  operating.torques:
  - -100.0
