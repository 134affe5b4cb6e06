# a shaft material misspelt
expect:
  path: shafts.input.material
  reason: ["no material of that name", "did you mean 'steel'?"]
set:
  shafts.input.material: steal
