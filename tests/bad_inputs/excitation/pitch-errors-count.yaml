# pitch errors given for two teeth of a 31-tooth pinion
expect:
  path: meshes.spur.excitation.modifications.driver.pitch_errors
  reason: ["one value per tooth of gear 'spur_pinion' (31 values, m)", "got 2"]
set:
  cases.designed.meshes.spur.excitation.modifications.driver.pitch_errors: [1.0e-6, 2.0e-6]
