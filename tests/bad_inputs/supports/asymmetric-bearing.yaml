# a bearing stiffness matrix that is not symmetric
expect:
  path: bearings.B1.stiffness.matrix
  reason: must be symmetric
set:
  bearings.B1.stiffness:
    matrix:
    - - 100000000.0
      - 1000000.0
      - 0.0
      - 0.0
      - 0.0
      - 0.0
    - - 0.0
      - 100000000.0
      - 0.0
      - 0.0
      - 0.0
      - 0.0
    - - 0.0
      - 0.0
      - 100000000.0
      - 0.0
      - 0.0
      - 0.0
    - - 0.0
      - 0.0
      - 0.0
      - 100000000.0
      - 0.0
      - 0.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.0
      - 100000000.0
      - 0.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.0
      - 0.0
      - 100000000.0
