# a bevel gear station away from its pitch apex distance
expect:
  path: gears.bevel_wheel.station
  reason: from the pitch apex
shift:
  gears.bevel_wheel.station: 0.01
