# one mesh on the coast flank, the other on drive
expect:
  path: meshes.bevel.flank
  reason: ["differs from meshes.spur.flank", "set meshes.bevel.flank: drive"]
set:
  meshes.bevel.flank: coast
