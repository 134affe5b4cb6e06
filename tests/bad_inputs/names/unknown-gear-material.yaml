# a gear material that is not among the materials
expect:
  path: gears.spur_wheel.material
  reason: ["no material of that name", "known materials: ['steel']"]
set:
  gears.spur_wheel.material: titanium
