# a shaft diameter in millimetres (named before the bearings' rigid-body modes)
expect:
  path: "shafts.input.sections[0].outer_diameter"
  reason: ["not a shaft diameter", "looks like mm", "write 0.045"]
set:
  shafts.input.sections.0.outer_diameter: 45
