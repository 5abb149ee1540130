name: x
canvas: [100000, 100000]
pads:
  - {name: a, grid: [1, 1], pitch_mm: 1, at: [0, 0]}
