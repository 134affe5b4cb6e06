# stub teeth on both spur gears: less than one pair in contact at a time
expect:
  path: gears.spur_pinion.addendum_coefficient
  reason: ["contact ratio", "< 1", "set gears.spur_pinion.addendum_coefficient:"]
set:
  gears.spur_pinion.addendum_coefficient: 0.4
  gears.spur_wheel.addendum_coefficient: 0.4
