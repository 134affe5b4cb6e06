# two speed blocks of one name
expect:
  path: operating.speeds_rpm[1].name
  reason: [must be unique, "block 0 has it", "approach_1"]
set:
  operating.speeds_rpm.1.name: approach
