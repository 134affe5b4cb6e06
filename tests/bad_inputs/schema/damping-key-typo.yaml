# a damping key misspelt (modal_ration)
expect:
  path: "damping.modal_ration"
  reason: ["did you mean 'modal_ratio'?"]
rename:
  damping.modal_ratio: modal_ration
