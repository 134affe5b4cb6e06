# a gear station beyond its shaft's end (0.35 m on a 0.3 m shaft)
expect:
  path: gears.spur_pinion.station
  reason: ["off shaft 'input'", "from 0 to 0.3 m"]
set:
  gears.spur_pinion.station: 0.35
