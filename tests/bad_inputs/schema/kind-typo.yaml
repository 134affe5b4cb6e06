# a gear kind misspelt
expect:
  path: "gears.spur_pinion.kind"
  reason: ["did you mean 'spur'?", "must be one of"]
set:
  gears.spur_pinion.kind: sprur
