# a disk placed beyond its shaft's end (0.31 m on a 0.3 m shaft)
expect:
  path: disks.fan.station
  reason: ["off shaft 'intermediate'", "from 0 to 0.3 m"]
set:
  disks:
    fan: {shaft: intermediate, station: 0.31, mass: 1.0, polar_inertia: 0.001, diametral_inertia: 0.0005}
