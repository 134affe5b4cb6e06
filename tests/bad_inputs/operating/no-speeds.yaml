# a speed block with a name only
expect:
  path: operating.speeds_rpm[1]
  reason: ["give either start, stop and num", "or values"]
set:
  operating.speeds_rpm.1: {name: nominal}
