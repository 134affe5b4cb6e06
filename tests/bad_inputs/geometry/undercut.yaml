# a 9-tooth pinion without profile shift (the wheel given the teeth the centre distance keeps)
expect:
  path: gears.spur_pinion.profile_shift
  reason: ["too few teeth (9)", "z ≥ 2 (h* − x) cos β / sin²α_t = 19", "set gears.spur_pinion.profile_shift ≥ 0.56"]
set:
  gears.spur_pinion.teeth: 9
  gears.spur_pinion.bore_diameter: 0.01
  gears.spur_wheel.teeth: 87
