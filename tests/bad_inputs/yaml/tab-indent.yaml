# a tab in the indentation
expect:
  path: <file>
  reason: ["line 139", "a tab in the indentation", "spaces"]
replace:
- ["\n  speeds_rpm:", "\n\tspeeds_rpm:"]
