# a case named no (a boolean in YAML 1.1)
expect:
  path: <file>
  reason: ["'no' is a boolean in YAML 1.1", "quote it"]
replace:
- ["cases:\n  optimal:", "cases:\n  no:"]
