# a negative shaft section length
expect:
  path: "shafts.input.sections[0].length"
  reason: ["must be > 0 m"]
set:
  shafts.input.sections.0.length: -0.08
