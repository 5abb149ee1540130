# Dexterous hand: 11 Paxini-style pads (configs/robots/dexterous_hand.urdf). Grids at 3.3 mm pitch
# cover each pad's box: fingertips 25 x 18 mm -> 7 x 5, proximal phalanges 30 x 18 mm -> 9 x 5,
# palm pads 25 x 80 mm -> 7 x 24. Rows run along the finger (palm: fingers to wrist), columns
# across. The canvas (37 x 24 taxels) is a picture of the hand seen from the palm side:
#
#   cols  0-4     6-10     12-16    18-22      (one empty column between fingers)
#   rows  0-6   ring tip  middle   index    thumb tip
#   rows 7-15   ring prox middle   index    thumb proximal
#   rows 16-22  palm_upper (24 columns)
#   rows 23-29  palm_mid
#   rows 30-36  palm_lower
#
# Empty cells read as zero force. The pad order below (the stitching order: CSV, tensor and
# `vtla tactile layout` order) follows configs/robots/README.md.
name: paxini_hand
description: dexterous hand, 11 Paxini-style pads (4 fingertips, 4 proximal phalanges, 3 palm)
sensor:
  model: paxini
  resolution: 0.1
  fx_range: [-12.8, 12.7]
  fy_range: [-12.8, 12.7]
  fz_range: [0.0, 25.5]
  noise_std: 0.0
image:
  mode: fixed
  interpolation: area
  size: 224
pads:
  - {name: index_tip_pad,       grid: [7, 5],  pitch_mm: 3.3, at: [0, 12]}
  - {name: middle_tip_pad,      grid: [7, 5],  pitch_mm: 3.3, at: [0, 6]}
  - {name: ring_tip_pad,        grid: [7, 5],  pitch_mm: 3.3, at: [0, 0]}
  - {name: thumb_tip_pad,       grid: [7, 5],  pitch_mm: 3.3, at: [0, 18]}
  - {name: index_proximal_pad,  grid: [9, 5],  pitch_mm: 3.3, at: [7, 12]}
  - {name: middle_proximal_pad, grid: [9, 5],  pitch_mm: 3.3, at: [7, 6]}
  - {name: ring_proximal_pad,   grid: [9, 5],  pitch_mm: 3.3, at: [7, 0]}
  - {name: thumb_proximal_pad,  grid: [9, 5],  pitch_mm: 3.3, at: [7, 18]}
  - {name: palm_upper_pad,      grid: [7, 24], pitch_mm: 3.3, at: [16, 0]}
  - {name: palm_mid_pad,        grid: [7, 24], pitch_mm: 3.3, at: [23, 0]}
  - {name: palm_lower_pad,      grid: [7, 24], pitch_mm: 3.3, at: [30, 0]}
