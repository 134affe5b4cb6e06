# the intermediate shaft 3 mm too close to the input shaft
expect:
  path: shafts.intermediate.origin
  reason: ["too close", "need 0.168 m", "move shafts.intermediate.origin to [0.03, 0.168, 0.0]"]
shift:
  shafts.intermediate.origin.1: -0.003
