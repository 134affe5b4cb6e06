# a shaft axis of zero length
expect:
  path: shafts.input.axis
  reason: zero vector
set:
  shafts.input.axis:
  - 0.0
  - 0.0
  - 0.0
