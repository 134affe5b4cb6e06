# a study file saved as Latin-1, not UTF-8
expect:
  path: <file>
  reason: ["line 2", "is not UTF-8"]
hex: 73747564793a0a20206e616d653a204dfc6c6c65722067656172626f780a
