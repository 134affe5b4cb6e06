# a shaft bore larger than its outer diameter
expect:
  path: shafts.input.sections[1].inner_diameter
  reason: must be smaller than outer_diameter
set:
  shafts.input.sections.1.inner_diameter: 0.06
