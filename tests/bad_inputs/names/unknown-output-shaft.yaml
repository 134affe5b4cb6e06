# the output station on a misspelt shaft
expect:
  path: operating.output.shaft
  reason: ["no shaft of that name", "did you mean 'output'?"]
set:
  operating.output.shaft: ouput
