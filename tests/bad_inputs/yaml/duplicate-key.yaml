# a key written twice in one mapping (YAML keeps the last one silently)
expect:
  path: operating.torques
  reason: ["line 139", "given twice", "first on line 138"]
replace:
- ["  torques:", "  torques: [500.0]\n  torques:"]
