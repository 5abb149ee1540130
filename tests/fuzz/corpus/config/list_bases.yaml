base: [base.yaml, scales/tiny.yaml]
policy: {name: multi}

--8<--
policy:
  chunk: 10
  from_left: true

--8<--
scale: tiny
presets: {p: {type: x, width: 4}}
