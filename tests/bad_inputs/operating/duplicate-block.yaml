# two speed blocks of one name
expect:
  path: operating.speeds_rpm[1].name
  reason: must be unique
set:
  operating.speeds_rpm.1.name: approach
