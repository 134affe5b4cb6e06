# a report torque that is not an input torque
expect:
  path: report.torques[1]
  reason: not an input torque of the case
set:
  report.torques:
  - 955.0
  - 600.0
