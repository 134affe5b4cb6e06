# two speed blocks that overlap (accepted, warned: the overlap is computed twice)
expect:
  path: operating.speeds_rpm[1]
  reason: overlaps block 'approach'
  warning: true
set:
  operating.speeds_rpm.1.start: 5600.0
