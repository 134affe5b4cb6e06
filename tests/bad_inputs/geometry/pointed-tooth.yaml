# an addendum so long that the tooth tip is pointed
expect:
  path: gears.spur_pinion
  reason: mesh 'spur'
set:
  gears.spur_pinion.addendum_coefficient: 1.9
