# a Young's modulus in MPa
expect:
  path: "materials.steel.youngs_modulus"
  reason: ["looks like MPa", "write 2.06e+11"]
set:
  materials.steel.youngs_modulus: 2.06e+5
