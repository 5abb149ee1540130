a: &x {k: [1, 2, 3]}
b: *x
c: !!str 5
d: 'quoted'
e: .inf
f: ~
g: [yes, no, 0x10]
