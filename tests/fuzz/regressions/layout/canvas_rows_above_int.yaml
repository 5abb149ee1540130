name: x
canvas: [3000000000, 1]
pads:
  - {name: a, grid: [1, 1], pitch_mm: 1, at: [0, 0]}
