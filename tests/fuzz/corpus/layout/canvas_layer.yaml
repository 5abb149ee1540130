name: edge
sensor: {model: paxini, resolution: 0.5, fx_range: [-1, 1], fy_range: [-1, 1], fz_range: [0, 2], noise_std: 0.1}
image: {mode: per_frame, interpolation: linear, size: 16}
canvas: [4, 8]
pads:
  - {name: a, grid: [2, 3], pitch_mm: 1.0, at: [0, 0], layer_mm: 0.2}
  - {name: b, grid: [1, 1], pitch_mm: 2.5, at: [3, 7]}
