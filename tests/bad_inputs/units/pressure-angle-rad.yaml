# a pressure angle in radians
expect:
  path: "gears.spur_pinion.pressure_angle_deg"
  reason: ["not a pressure angle", "in degrees", "looks like rad", "write 20"]
set:
  gears.spur_pinion.pressure_angle_deg: 0.349
