# a top-level key misspelt
expect:
  path: <root>
  reason: unknown key(s) ['meshs']
set:
  meshs: {}
