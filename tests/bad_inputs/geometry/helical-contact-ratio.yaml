# a helical pair of narrow stub teeth: overlap and transverse ratios together below 1
# (shafts placed at the helical centre distance 0.0035 × 96 / (2 cos 10°) = 0.170592 m)
expect:
  path: gears.spur_pinion.addendum_coefficient
  reason: ["total contact ratio", "< 1", "or widen face_width to ≥"]
set:
  gears.spur_pinion: {shaft: input, station: 0.15, kind: helical, teeth: 31, module: 0.0035,
                      face_width: 0.008, pressure_angle_deg: 20.0, helix_angle_deg: 10.0,
                      hand: right, addendum_coefficient: 0.45, bore_diameter: 0.045,
                      material: steel}
  gears.spur_wheel: {shaft: intermediate, station: 0.12, kind: helical, teeth: 65,
                     module: 0.0035, face_width: 0.008, pressure_angle_deg: 20.0,
                     helix_angle_deg: 10.0, hand: left, addendum_coefficient: 0.45,
                     bore_diameter: 0.060, material: steel}
  shafts.intermediate.origin.1: 0.170592
  shafts.output.origin.1: 0.170592
