# a gear module of zero
expect:
  path: "gears.spur_pinion.module"
  reason: ["must be > 0 m"]
set:
  gears.spur_pinion.module: 0
