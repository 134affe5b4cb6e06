# a gear on a misspelt shaft
expect:
  path: gears.spur_pinion.shaft
  reason: ["no shaft of that name", "did you mean 'input'?"]
set:
  gears.spur_pinion.shaft: inptu
