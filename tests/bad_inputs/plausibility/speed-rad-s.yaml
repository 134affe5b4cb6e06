# a speed block in rad/s (600–650 for a 6000 rpm gearbox; low speeds are legitimate: a warning)
expect:
  path: "operating.speeds_rpm[0].start"
  reason: ["unusual for an input speed", "looks like rad/s", "write 5730"]
  warning: true
set:
  operating.speeds_rpm:
  - {name: nominal, start: 600.0, stop: 650.0, num: 6}
  export.speeds_rpm: []
