# a mesh naming its driven gear with a typo
expect:
  path: meshes.spur.driven
  reason: ["no gear of that name", "did you mean 'spur_wheel'?"]
set:
  meshes.spur.driven: spur_wheal
