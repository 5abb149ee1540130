name: x
pads:
  - {name: a, grid: [4096, 4096], pitch_mm: 1, at: [65536, 65536]}
