# the wheel's module mistyped: the pinion and the centre distance both fit 3.5 mm
expect:
  path: gears.spur_wheel.module
  reason: [differs from its mate 'spur_pinion', "set gears.spur_wheel.module: 0.0035"]
set:
  gears.spur_wheel.module: 0.003
