# the torques key in the singular
expect:
  path: "operating.torque"
  reason: ["did you mean 'torques'?"]
rename:
  operating.torques: torque
