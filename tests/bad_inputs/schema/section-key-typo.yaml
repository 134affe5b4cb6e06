# a shaft section key shortened (outer_diam)
expect:
  path: "shafts.input.sections[0].outer_diam"
  reason: ["did you mean 'outer_diameter'?"]
rename:
  shafts.input.sections.0.outer_diameter: outer_diam
