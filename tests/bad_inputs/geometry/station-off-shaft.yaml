# a bearing placed beyond its shaft's end
expect:
  path: bearings.B1.station
  reason: ["station is off shaft 'input'", "give a station from 0 to 0.3 m"]
set:
  bearings.B1.station: 5.0
