# a wheel addendum longer than the pinion's dedendum: its tips cut into the pinion's root
expect:
  path: gears.spur_wheel.addendum_coefficient
  reason: ["tip-to-root clearance", "set gears.spur_wheel.addendum_coefficient ≤ 1.215"]
set:
  gears.spur_wheel.addendum_coefficient: 1.3
