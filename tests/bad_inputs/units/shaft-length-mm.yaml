# a shaft section length in millimetres
expect:
  path: "shafts.intermediate.sections[1].length"
  reason: ["looks like mm", "write 0.2"]
set:
  shafts.intermediate.sections.1.length: 200
