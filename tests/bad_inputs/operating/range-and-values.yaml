# a speed block with both a range and a list of values
expect:
  path: operating.speeds_rpm[1]
  reason: ["give either start, stop and num", "or values"]
set:
  operating.speeds_rpm.1.values: [5700.0, 6000.0]
