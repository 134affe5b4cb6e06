# a report case listed twice
expect:
  path: report.cases[1]
  reason: listed twice
set:
  report.cases:
  - optimal
  - optimal
