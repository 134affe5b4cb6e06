# a bearing placed beyond its shaft's end
expect:
  path: bearings.B1.station
  reason: station is off shaft 'input'
set:
  bearings.B1.station: 5.0
