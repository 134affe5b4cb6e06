# gears of one mesh with different modules
expect:
  path: gears.spur_wheel.module
  reason: differs from its mate
set:
  gears.spur_wheel.module: 0.004
