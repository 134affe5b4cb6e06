# the pinion's module mistyped: its mate and the centre distance both fit 3.5 mm
expect:
  path: gears.spur_pinion.module
  reason: [differs from its mate 'spur_wheel', "fits module 0.0035 m", "set gears.spur_pinion.module: 0.0035"]
set:
  gears.spur_pinion.module: 0.004
