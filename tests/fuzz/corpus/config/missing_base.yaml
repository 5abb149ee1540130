# Names a base file that does not exist.
base: no_such_base.yaml
policy:
  chunk: 4
