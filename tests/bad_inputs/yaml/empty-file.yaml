# an empty study file
expect:
  path: <file>
  reason: the study file is empty
text: ""
