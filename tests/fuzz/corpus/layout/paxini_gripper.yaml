# Two-finger gripper: one Paxini-style pad on each finger (configs/robots/parallel_gripper.urdf,
# pads `left_pad`, `right_pad`, 20 x 30 mm). Each pad is a 9 x 6 grid at 3.3 mm pitch (29.7 x
# 19.8 mm): the regular grid closest to the 52-taxel Gen2 fingertip module over that area (54
# taxels). Rows run along the finger (pad y), columns across it (pad x); taxel t is row t / 6,
# column t % 6. Stitched side by side: a 9 x 12 canvas, left pad on the left.
name: paxini_gripper
description: parallel gripper, 2 Paxini-style fingertip pads side by side
sensor:
  model: paxini            # wire format: Fx, Fy int8, Fz uint8, 0.1 N per unit
  resolution: 0.1          # N per unit
  fx_range: [-12.8, 12.7]  # N
  fy_range: [-12.8, 12.7]
  fz_range: [0.0, 25.5]
  noise_std: 0.0           # N, Gaussian, before quantisation
image:
  mode: fixed              # fixed | per_frame (docs/tactile.md)
  interpolation: area      # area | linear (cv::INTER_AREA | cv::INTER_LINEAR)
  size: 224                # encoder input, size x size
pads:                      # stitching order; `at` = [row, col] of the pad's first taxel, in taxels
  - {name: left_pad,  grid: [9, 6], pitch_mm: 3.3, at: [0, 0]}
  - {name: right_pad, grid: [9, 6], pitch_mm: 3.3, at: [0, 6]}
