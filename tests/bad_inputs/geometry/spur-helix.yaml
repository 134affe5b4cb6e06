# a helix angle on a spur gear
expect:
  path: gears.spur_pinion.helix_angle_deg
  reason: no helix angle
set:
  gears.spur_pinion.helix_angle_deg: 10.0
