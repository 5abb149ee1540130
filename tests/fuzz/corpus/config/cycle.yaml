base: base.yaml
a: 1

--8<--
base: child.yaml
b: 2
