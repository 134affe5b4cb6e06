# a face width in millimetres (30 m is not a gear face width)
expect:
  path: "gears.spur_pinion.face_width"
  reason: ["not a gear face width", "looks like mm", "write 0.03"]
set:
  gears.spur_pinion.face_width: 30
