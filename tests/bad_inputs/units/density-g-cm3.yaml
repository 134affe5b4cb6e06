# a density in g/cm³
expect:
  path: "materials.steel.density"
  reason: ["not a density", "looks like g/cm³", "write 7850"]
set:
  materials.steel.density: 7.85
