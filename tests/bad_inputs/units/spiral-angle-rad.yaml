# a spiral angle in radians
expect:
  path: "gears.bevel_pinion.spiral_angle_deg"
  reason: ["looks like rad", "write 30"]
set:
  gears.bevel_pinion.spiral_angle_deg: 0.5236
