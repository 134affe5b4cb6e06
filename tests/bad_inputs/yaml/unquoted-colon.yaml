# a second colon on one line
expect:
  path: <file>
  reason: ["line 138", "mapping values are not allowed here"]
replace:
- ["  torques:", "  torques: 500: 955"]
