# a flow mapping left unclosed
expect:
  path: <file>
  reason: ["line 143", "YAML syntax", "began on line 142"]
replace:
- ["num: 85}", "num: 85"]
