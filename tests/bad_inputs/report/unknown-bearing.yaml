# a report bearing that does not exist
expect:
  path: report.bearings[1]
  reason: no bearing of that name
set:
  report.bearings:
  - B1
  - B9
