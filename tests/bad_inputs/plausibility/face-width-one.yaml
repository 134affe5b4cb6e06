# a face width of 1 (1 mm meant; 1 m is possible but unusual)
expect:
  path: "gears.spur_pinion.face_width"
  reason: ["unusual for a gear face width", "looks like mm", "write 0.001"]
  warning: true
set:
  gears.spur_pinion.face_width: 1
