# a shaft origin that leaves the spur pair out of mesh
expect:
  path: gears.spur_wheel.station
  reason: centre distance
shift:
  shafts.intermediate.origin.1: 0.002
