# a tip relief of 5 mm
expect:
  path: meshes.spur.excitation.modifications
  reason: tip_relief
set:
  cases.designed.meshes.spur.excitation.modifications.driver.tip_relief: 0.005
