# bevel shaft axes that do not intersect
expect:
  path: shafts.output.origin
  reason: miss each other
shift:
  shafts.output.origin.1: 0.01
