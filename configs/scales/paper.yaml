# Paper scale (OmniVTLA §4): SigLIP So400m/14 at 224 px, tactile ViT-L/14, Gemma-2B backbone,
# 300M action expert, chunk 50. Counted on the `meta` device by `vtla inspect` without allocating;
# run where a GPU is (`runtime.device: cuda`).
scale: paper
runtime:
  device: cpu
  dtype: float32
  threads: 2
  seed: 0
