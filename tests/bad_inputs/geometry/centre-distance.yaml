# a shaft origin that leaves the spur pair out of mesh (the intermediate shaft 2 mm too far)
expect:
  path: shafts.intermediate.origin
  reason: [centre distance, "0.17 m", "need 0.168 m", "move shafts.intermediate.origin to [0.03, 0.168, 0.0]"]
shift:
  shafts.intermediate.origin.1: 0.002
