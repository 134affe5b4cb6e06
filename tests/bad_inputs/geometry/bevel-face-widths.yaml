# bevel gears of different face widths
expect:
  path: gears.bevel_wheel.face_width
  reason: same face width
set:
  gears.bevel_wheel.face_width: 0.03
