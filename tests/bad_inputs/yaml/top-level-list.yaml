# a study written as a list
expect:
  path: <root>
  reason: the top level is a list, not a mapping
text: "- gears\n- meshes\n"
