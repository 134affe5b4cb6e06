# a reference case that does not exist
expect:
  path: report.reference_case
  reason: no case of that name
set:
  report.reference_case: ideal
