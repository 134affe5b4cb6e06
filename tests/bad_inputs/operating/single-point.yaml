# a speed block of one point whose start and stop differ
expect:
  path: operating.speeds_rpm[0].num
  reason: ["ambiguous", "num ≥ 2", "stop = start"]
set:
  operating.speeds_rpm.0.num: 1
