# a solver method with a hyphen
expect:
  path: "solver.method"
  reason: ["did you mean 'harmonic_balance'?"]
set:
  solver.method: harmonic-balance
