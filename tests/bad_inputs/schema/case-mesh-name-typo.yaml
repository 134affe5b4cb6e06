# a case overrides a mesh whose name it misspells (a new, incomplete mesh)
expect:
  path: meshes.spurr
  reason: ["required key missing", "'spurr' is a new entry of meshes", "did you mean 'spur'?"]
set:
  cases.optimal.meshes.spurr: {excitation: {harmonics: [{order: 1, amplitude: 0.2}]}}
