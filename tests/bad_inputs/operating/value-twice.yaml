# a speed listed twice in a block of values
expect:
  path: operating.speeds_rpm[1].values[2]
  reason: ["listed twice", "rpm"]
set:
  operating.speeds_rpm.1: {name: nominal, values: [5700.0, 6000.0, 6000.0]}
