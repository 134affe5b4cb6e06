# a coupling whose other end is beyond the other shaft's end
expect:
  path: couplings.spline.to.station
  reason: ["off shaft 'intermediate'", "from 0 to 0.3 m"]
set:
  couplings:
    spline:
      shaft: input
      station: 0.3
      to: {shaft: intermediate, station: 0.4}
      stiffness: {radial: 1.0e+8, torsion: 1.0e+5}
