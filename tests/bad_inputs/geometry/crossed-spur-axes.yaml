# a spur pair on shafts whose axes cross (the input shaft tilted)
expect:
  path: shafts.input.axis
  reason: ["needs parallel shaft axes", "cross at 11.31 deg", "set shafts.input.axis: [1.0, 0.0, 0.0]"]
set:
  shafts.input.axis: [1.0, 0.0, 0.2]
