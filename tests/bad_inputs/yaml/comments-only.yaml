# a study file of comments only
expect:
  path: <file>
  reason: the study file is empty
text: "# my study\n# to be written\n"
