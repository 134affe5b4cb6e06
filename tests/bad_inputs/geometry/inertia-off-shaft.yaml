# the load inertia placed beyond the output shaft's end
expect:
  path: inertias.load.station
  reason: ["off shaft 'output'", "from 0 to 0.45 m"]
set:
  inertias.load.station: 0.5
