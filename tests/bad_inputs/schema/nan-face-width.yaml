# a face width of .nan (YAML's not-a-number)
expect:
  path: "gears.spur_pinion.face_width"
  reason: ["must be a finite number"]
set:
  gears.spur_pinion.face_width: .nan
