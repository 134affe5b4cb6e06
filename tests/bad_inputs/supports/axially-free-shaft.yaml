# the only axial support removed
expect:
  path: bearings
  reason: zero-energy mode
set:
  bearings.B7.stiffness.axial: 0.0
