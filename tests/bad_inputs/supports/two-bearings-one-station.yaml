# a bearing pasted twice: B9 at B4's station of the intermediate shaft
expect:
  path: bearings.B9.station
  reason: ["bearing 'B4' is already at station 0.18 m of shaft 'intermediate'", "summed stiffness"]
set:
  bearings.B9: {shaft: intermediate, station: 0.18, stiffness: {radial: 4.0e+8, tilt: 2.0e+4}}
