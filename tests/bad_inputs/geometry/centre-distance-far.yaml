# the intermediate shaft 5 cm too far from the input shaft: the gears do not touch
expect:
  path: shafts.intermediate.origin
  reason: ["do not reach each other", "move shafts.intermediate.origin to [0.03, 0.168, 0.0]"]
shift:
  shafts.intermediate.origin.1: 0.05
