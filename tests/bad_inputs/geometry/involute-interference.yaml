# a 9-tooth pinion shifted against undercut and a long-addendum wheel shifted the other way:
# the wheel's tip reaches past the pinion's interference point
expect:
  path: gears.spur_wheel.addendum_coefficient
  reason: ["interference", "set gears.spur_wheel.addendum_coefficient ≤"]
set:
  gears.spur_pinion.teeth: 9
  gears.spur_pinion.profile_shift: 0.6
  gears.spur_pinion.bore_diameter: 0.01
  gears.spur_wheel.teeth: 87
  gears.spur_wheel.profile_shift: -0.6
  gears.spur_wheel.addendum_coefficient: 1.2
  gears.spur_wheel.dedendum_coefficient: 1.6
