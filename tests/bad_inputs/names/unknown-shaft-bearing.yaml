# a bearing on a misspelt shaft
expect:
  path: bearings.B3.shaft
  reason: ["no shaft of that name", "did you mean 'intermediate'?"]
set:
  bearings.B3.shaft: intermediat
