# a face width written with its unit
expect:
  path: "gears.spur_pinion.face_width"
  reason: ["40 mm is 0.04 m", "write 0.04"]
set:
  gears.spur_pinion.face_width: 40 mm
