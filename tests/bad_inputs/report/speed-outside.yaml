# a report speed outside every speed block
expect:
  path: report.speeds_rpm[1]
  reason: outside every speed block of the case (4000–5680, 5700–6300 rpm)
set:
  report.speeds_rpm:
  - 6000.0
  - 3000.0
