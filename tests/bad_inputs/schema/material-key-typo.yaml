# young_modulus for youngs_modulus
expect:
  path: "materials.steel.young_modulus"
  reason: ["did you mean 'youngs_modulus'?"]
rename:
  materials.steel.youngs_modulus: young_modulus
