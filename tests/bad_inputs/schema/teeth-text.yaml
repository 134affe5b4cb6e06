# a tooth count given as a word
expect:
  path: gears.spur_pinion.teeth
  reason: must be of type integer
set:
  gears.spur_pinion.teeth: many
