# a gear key misspelt inside a case (modul)
expect:
  path: "gears.spur_pinion.modul"
  reason: ["did you mean 'module'?"]
set:
  cases.optimal.gears: {spur_pinion: {modul: 0.004}}
