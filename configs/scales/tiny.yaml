# Tiny scale: what trains and runs on 2 CPU cores (tests, the demo, the simulated ablation).
# Variants sit on a scale with `base: ../scales/tiny.yaml`; the neural blocks' sizes join this file
# when the neural plugins land.
scale: tiny
runtime:
  device: cpu
  dtype: float32
  threads: 2   # LibTorch intra-op threads; OpenBLAS is set to the same so they do not oversubscribe
  seed: 0
