# a report speed list given as a word
expect:
  path: report.speeds_rpm
  reason: must be one of ['worst']
set:
  report.speeds_rpm: all
