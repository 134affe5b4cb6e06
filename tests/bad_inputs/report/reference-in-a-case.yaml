# the study-wide reference case set inside a case
expect:
  path: report.reference_case
  reason: a study-wide key
set:
  cases.optimal.report:
    reference_case: optimal
