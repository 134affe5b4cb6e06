# a Young's modulus in GPa
expect:
  path: "materials.steel.youngs_modulus"
  reason: ["not a Young's modulus", "looks like GPa", "write 2.06e+11"]
set:
  materials.steel.youngs_modulus: 206
