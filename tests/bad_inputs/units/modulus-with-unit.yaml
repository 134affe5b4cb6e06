# a Young's modulus written with its unit
expect:
  path: "materials.steel.youngs_modulus"
  reason: ["206 GPa is 2.06e+11 Pa", "write 2.06e+11"]
set:
  materials.steel.youngs_modulus: 206 GPa
