# Paper scale (OmniVTLA §4, pi0 sizes from openpi): SigLIP So400m/14 at 224 px (256 tokens per
# image), tactile ViT-L/14 (CLIP architecture, as AnyTouch), Gemma-2B backbone, 300M action
# expert, chunk 50, state/actions padded to 32. Counted on the `meta` device by `vtla inspect
# --scale paper` without allocating; run where a GPU is (`runtime.device: cuda`). The presets
# have the names of scales/tiny.yaml, so every variant file serves both scales.
scale: paper
runtime:
  device: cpu
  dtype: float32
  threads: 2
  seed: 0
presets:
  # --- pi0 family -------------------------------------------------------------------------
  cameras:
    type: encoder.vit
    flavour: siglip
    inputs: [images/base, images/wrist]
    image_size: 224
    patch_size: 14
    width: 1152
    depth: 27
    heads: 16
    mlp_dim: 4304
    pooling: tokens
    projection: 2048
    init: pretrained-siglip
  prompt:
    type: encoder.text
    tokenizer: ../tokenizers/paligemma.model   # the public PaliGemma tokenizer; loaded at first encode
    vocab_size: 257152
    width: 2048
    max_length: 48
  tactile_siglip:
    type: encoder.vit
    flavour: siglip
    inputs: [tactile/gripper]
    image_size: 224
    patch_size: 14
    width: 1152
    depth: 27
    heads: 16
    mlp_dim: 4304
    pooling: tokens
    projection: 2048
  tactile_clip:       # CLIP ViT-L/14
    type: encoder.vit
    flavour: clip
    inputs: [tactile/gripper]
    image_size: 224
    patch_size: 14
    width: 1024
    depth: 24
    heads: 16
    mlp_dim: 4096
    pooling: tokens
    projection: 2048
  tactile_tac:
    preset: tactile_clip
    flavour: tac
    sensors: [paxini_gripper, paxini_hand]
    sensor: paxini_gripper
  backbone:           # gemma_2b
    type: fusion.prefix_transformer
    width: 2048
    depth: 18
    mlp_dim: 16384
    heads: 8
    kv_heads: 1
    head_dim: 256
  flow_expert:        # gemma_300m
    type: action_head.flow_matching
    horizon: 50
    action_dim: 32
    state_dim: 32
    width: 1024
    depth: 18
    mlp_dim: 4096
    heads: 8
    kv_heads: 1
    head_dim: 256
    steps: 10
  flow_expert_hand:   # pi0 pads the hand's 25-D actions/state to 32 as well
    preset: flow_expert
  gripper_observation:
    cameras: [images/base, images/wrist]
    image_size: 224
    tactile:
      - {key: tactile/gripper, layout: ../sensors/paxini_gripper.yaml, size: 224, mode: fixed}
    prompt: pick up the short can and move it to the plate
  hand_observation:
    cameras: [images/base, images/wrist]
    image_size: 224
    tactile:
      - {key: tactile/hand, layout: ../sensors/paxini_hand.yaml, size: 224, mode: fixed}
    prompt: pick up the coffee bottle and move it to the plate
  # --- Diffusion Policy family (VA / VTA): DP's defaults, chunk 64 as the paper -----------
  dp_cameras:
    type: encoder.resnet
    inputs: [images/base, images/wrist]
    image_size: 224
    out_width: 64
  dp_state:
    type: encoder.state
    state_dim: 10
    width: 10
  dp_tactile:
    type: encoder.resnet
    inputs: [tactile/gripper]
    image_size: 224
    out_width: 64
  dp_fusion:
    type: fusion.concat
    widths: [64, 10]
    lengths: [2, 1]   # 138 per step, x 2 observation steps = 276
    history: 2
  dp_fusion_tactile:
    type: fusion.concat
    widths: [64, 10, 64]
    lengths: [2, 1, 1]   # 202 x 2 = 404
    history: 2
  dp_head:
    type: action_head.diffusion
    horizon: 64
    action_dim: 10
    global_cond_dim: 276
  dp_head_tactile:
    preset: dp_head
    global_cond_dim: 404
  dp_observation:
    preset: gripper_observation
    history: 2        # Diffusion Policy's observation steps: t-1 and t
  # --- training recipes (docs/training.md) --------------------------------------------------
  # The paper's appendix: the pi0 family fine-tuned with openpi's recipe (AdamW b1 0.9, b2 0.95,
  # eps 1e-8, wd 1e-10 on every parameter; global-norm clip 1.0; warmup 1K from peak / 1001 to
  # 2.5e-5, cosine to 2.5e-6 at 30K; batch 32; EMA 0.99; crop 95% + rotation +-5 deg on non-wrist
  # cameras, colour jitter on all). Diffusion Policy from scratch (AdamW 1e-4, betas 0.95 / 0.999,
  # wd 1e-6, 500 warmup steps, cosine; EMA with its power-0.75 warmup to 0.9999; 200K steps,
  # --- representation learning (the names of scales/tiny.yaml; AnyTouch / CLIP ViT-L/14 sizes) ---
  vl_vision_siglip:
    preset: cameras
    inputs: [image]
    pooling: map
    projection: 0
    init: scratch
  vl_vision_clip:
    preset: tactile_clip
    inputs: [image]
    pooling: cls
    projection: 768
  vl_text_siglip:     # SigLIP So400m's text tower
    type: encoder.text
    tokenizer: ../tokenizers/vl.model
    vocab_size: 32000
    width: 1152
    max_length: 64
    depth: 27
    heads: 16
    mlp_dim: 4304
    causal: false
    pooling: last
    activation: gelu_tanh
    projection: 1152
  vl_text_clip:       # CLIP ViT-L/14's text tower
    type: encoder.text
    tokenizer: ../tokenizers/vl.model
    vocab_size: 49408
    width: 768
    max_length: 77
    depth: 12
    heads: 12
    causal: true
    pooling: eot
    activation: quick_gelu
    projection: 768
  touch_tower:
    preset: tactile_tac
    inputs: [tactile/touch]
    pooling: tokens
    projection: 0
  mae_decoder: {width: 512, depth: 8, heads: 16}
  pretrain_vl:
    steps: 100000
    batch: 4096
    optimizer: {type: adamw, betas: [0.9, 0.98], eps: 1.0e-6, weight_decay: 0.2}
    schedule: {type: cosine, peak_lr: 5.0e-4, warmup_steps: 2000, decay_steps: 100000, final_lr: 0.0}
    clip_grad_norm: 1.0
    validation: {fraction: 0.02, every: 2000, batches: 4}
    checkpoint: {every: 2000, keep: 3}
    log_every: 100
  pretrain_mae:       # MAE: lr 1.5e-4 x batch/256
    steps: 50000
    batch: 256
    optimizer: {type: adamw, betas: [0.9, 0.95], eps: 1.0e-8, weight_decay: 0.05}
    schedule: {type: cosine, peak_lr: 1.5e-4, warmup_steps: 2000, decay_steps: 50000, final_lr: 0.0}
    clip_grad_norm: 0.0
    validation: {fraction: 0.1, every: 2000, batches: 4}
    checkpoint: {every: 2000, keep: 3}
    log_every: 100
  align_recipe:       # AnyTouch stage 2
    steps: 20000
    batch: 256
    optimizer: {type: adamw, betas: [0.9, 0.99], eps: 1.0e-8, weight_decay: 0.1}
    schedule: {type: cosine, peak_lr: 2.0e-4, warmup_steps: 1000, decay_steps: 20000, final_lr: 0.0}
    clip_grad_norm: 0.0
    validation: {fraction: 0.1, every: 1000, batches: 4}
    checkpoint: {every: 1000, keep: 3}
    log_every: 100
  # batch 32, 2 observation steps; random crop only, no clipping).
  train_pi0:
    steps: 30000
    batch: 32
    n_obs_steps: 1
    optimizer: {type: adamw, betas: [0.9, 0.95], eps: 1.0e-8, weight_decay: 1.0e-10}
    schedule: {type: cosine, peak_lr: 2.5e-5, warmup_steps: 1000, decay_steps: 30000, final_lr: 2.5e-6}
    clip_grad_norm: 1.0
    ema: {decay: 0.99}
    augment: {crop_scale: 0.95, rotate_deg: 5, brightness: 0.3, contrast: 0.4, saturation: 0.5, wrist_cameras: [images/wrist]}
    validation: {fraction: 0.1, every: 1000, batches: 16}
    checkpoint: {every: 1000, keep: 3}
    log_every: 100
    loader: {workers: 4, prefetch: 8}
  train_dp:
    steps: 200000
    batch: 32
    n_obs_steps: 2
    optimizer: {type: adamw, betas: [0.95, 0.999], eps: 1.0e-8, weight_decay: 1.0e-6}
    schedule: {type: cosine, peak_lr: 1.0e-4, warmup_steps: 500, decay_steps: 200000, final_lr: 0.0}
    clip_grad_norm: 0.0
    ema: {decay: 0.9999, power: 0.75}
    augment: {crop_scale: 0.95, rotate_deg: 0, brightness: 0, contrast: 0, saturation: 0}
    validation: {fraction: 0.1, every: 5000, batches: 16}
    checkpoint: {every: 5000, keep: 3}
    log_every: 100
    loader: {workers: 4, prefetch: 8}
