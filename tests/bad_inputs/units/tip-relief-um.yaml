# a tip relief in micrometres, in a case
expect:
  path: "meshes.spur.excitation.modifications.driver.tip_relief"
  reason: ["not a tip relief", "looks like µm", "write 5e-05"]
set:
  cases.designed.meshes.spur.excitation.modifications.driver.tip_relief: 50
