# a gear module in millimetres
expect:
  path: "gears.spur_pinion.module"
  reason: ["<= 0.1 m", "in metres", "3.5 looks like mm", "write 0.0035"]
set:
  gears.spur_pinion.module: 3.5
