# a reference case not among the report's cases
expect:
  path: report.reference_case
  reason: not among report.cases
set:
  report.cases:
  - optimal
  - realistic
  report.reference_case: designed
