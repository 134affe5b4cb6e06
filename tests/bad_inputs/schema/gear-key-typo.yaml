# a gear key misspelt (face_widht)
expect:
  path: "gears.spur_pinion.face_widht"
  reason: ["unknown key 'face_widht'", "did you mean 'face_width'?", "allowed keys:"]
rename:
  gears.spur_pinion.face_width: face_widht
