# a modal damping ratio in per cent
expect:
  path: "damping.modal_ratio"
  reason: ["<= 1", "not a percentage", "looks like %", "write 0.02"]
set:
  damping.modal_ratio: 2
