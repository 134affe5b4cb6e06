# a ground bearing placed within the face of a gear (accepted, warned: the mesh force then goes
# straight into the bearing without the shaft bending between them)
expect:
  path: bearings.B4.station
  reason: within the face of gear 'spur_wheel'
  warning: true
set:
  bearings.B4.station: 0.125
