# an inertia on a shaft that does not exist
expect:
  path: inertias.engine.shaft
  reason: ["no shaft of that name", "known shafts: ['input', 'intermediate', 'output']"]
set:
  inertias.engine.shaft: engine
