# the input shaft left on one bearing without tilt stiffness (B1 deleted, B2's tilt set to 0)
expect:
  path: bearings
  reason: ["shaft 'input' is free in", "tilt", "a second radial bearing at another station", "['B2']"]
delete:
- bearings.B1
set:
  bearings.B2.stiffness.tilt: 0.0
