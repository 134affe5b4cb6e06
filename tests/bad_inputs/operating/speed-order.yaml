# a speed block whose stop is below its start
expect:
  path: operating.speeds_rpm[0].stop
  reason: [must not be below start (4000 rpm), swap start and stop]
set:
  operating.speeds_rpm.0.stop: 1000.0
