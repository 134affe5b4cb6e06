# a report case that does not exist
expect:
  path: report.cases[1]
  reason: no case of that name
set:
  report.cases:
  - optimal
  - nominal
