# a runout in micrometres, in a case
expect:
  path: "meshes.spur.excitation.modifications.driver.runout"
  reason: ["looks like µm", "write 5e-06"]
set:
  cases.designed.meshes.spur.excitation.modifications.driver.runout: 5
