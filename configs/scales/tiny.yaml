# Tiny scale: what trains and runs on 2 CPU cores (tests, the demo, the simulated ablation).
# Variants sit on a scale (`base: [../scales/tiny.yaml, ...]`) and name these presets; `--scale
# paper` swaps this file for paper.yaml, whose presets have the same names at the paper's sizes.
# Architecture per preset follows the paper variant table (docs/configs.md, "Variants").
scale: tiny
runtime:
  device: cpu
  dtype: float32
  # LibTorch intra-op and OpenBLAS threads (one pool: OpenBLAS on OpenMP). 1 here: a tiny act() at
  # batch 1 is ~600 small ops, most below the size worth splitting: 2 threads ran 0.85-1.27x as fast
  # as 1 (bench/compare_policy.sh), and 1 leaves the other core to tests or rollout workers running
  # beside it. Batches, training and the paper scale do scale with threads: give them --threads N.
  threads: 1
  seed: 0
presets:
  # --- pi0 family -------------------------------------------------------------------------
  cameras:            # one SigLIP-architecture ViT shared by both cameras (pi0), projected to the backbone
    type: encoder.vit
    flavour: siglip
    inputs: [images/base, images/wrist]
    image_size: 64
    patch_size: 16
    width: 64
    depth: 2
    heads: 2
    mlp_dim: 128
    pooling: tokens
    projection: 64
    init: pretrained-siglip
  prompt:
    type: encoder.text
    tokenizer: ../tokenizers/tiny.model
    vocab_size: 512
    width: 64
    max_length: 16
  tactile_siglip:     # a SigLIP-architecture ViT on the tactile image (VTLA-Pre, first dual path)
    type: encoder.vit
    flavour: siglip
    inputs: [tactile/gripper]
    image_size: 32
    patch_size: 8
    width: 64
    depth: 2
    heads: 2
    mlp_dim: 128
    pooling: tokens
    projection: 64
  tactile_clip:       # a CLIP-architecture ViT on the tactile image (VTLA-FS)
    type: encoder.vit
    flavour: clip
    inputs: [tactile/gripper]
    image_size: 32
    patch_size: 8
    width: 64
    depth: 2
    heads: 2
    mlp_dim: 128
    pooling: tokens
    projection: 64
  tactile_tac:        # CLIP architecture + AnyTouch sensor tokens (Tac-ViT / SA-ViT / CLIP-initialised)
    preset: tactile_clip
    flavour: tac
    sensors: [paxini_gripper, paxini_hand]
    sensor: paxini_gripper
  backbone:
    type: fusion.prefix_transformer
    width: 64
    depth: 2
    mlp_dim: 128
    heads: 2
    kv_heads: 1
    head_dim: 32
  flow_expert:
    type: action_head.flow_matching
    horizon: 10
    action_dim: 10
    state_dim: 10
    width: 32
    depth: 2
    mlp_dim: 64
    heads: 2
    kv_heads: 1
    head_dim: 32
    steps: 10
  flow_expert_hand:   # 25-D actions and state (3 position + 6D rotation + 16 hand joints)
    preset: flow_expert
    action_dim: 25
    state_dim: 25
  gripper_observation:
    cameras: [images/base, images/wrist]
    image_size: 64
    tactile:
      - {key: tactile/gripper, layout: ../sensors/paxini_gripper.yaml, size: 32, mode: fixed}
    prompt: pick up the short can and move it to the plate
  hand_observation:
    cameras: [images/base, images/wrist]
    image_size: 64
    tactile:
      - {key: tactile/hand, layout: ../sensors/paxini_hand.yaml, size: 32, mode: fixed}
    prompt: pick up the coffee bottle and move it to the plate
  # --- Diffusion Policy family (VA / VTA) ------------------------------------------------
  dp_cameras:         # one ResNet-18 (GroupNorm, spatial softmax) per camera, at a quarter of DP's width
    type: encoder.resnet
    inputs: [images/base, images/wrist]
    image_size: 64
    width: 16
    group_size: 8
    num_keypoints: 16
    out_width: 32
  dp_state:
    type: encoder.state
    state_dim: 10
    width: 10
  dp_tactile:         # VTA: a ResNet-18 on the tactile image
    type: encoder.resnet
    inputs: [tactile/gripper]
    image_size: 64
    width: 16
    group_size: 8
    num_keypoints: 16
    out_width: 32
  dp_fusion:          # Diffusion Policy's 2 observation steps (dp_observation.history)
    type: fusion.concat
    widths: [32, 10]
    lengths: [2, 1]   # per step: 2 cameras x 32 + state 10 = 74; x 2 steps = 148
    history: 2
  dp_fusion_tactile:
    type: fusion.concat
    widths: [32, 10, 32]
    lengths: [2, 1, 1]   # (74 + 32) x 2 = 212
    history: 2
  dp_head:
    type: action_head.diffusion
    horizon: 16
    action_dim: 10
    global_cond_dim: 148
    down_dims: [32, 64, 128]
    diffusion_step_embed_dim: 32
  dp_head_tactile:
    preset: dp_head
    global_cond_dim: 212
  dp_observation:     # the ResNet's spatial softmax needs >= 64 px (32 px leaves a 1x1 map at layer4)
    cameras: [images/base, images/wrist]
    image_size: 64
    history: 2        # Diffusion Policy's observation steps: t-1 and t
    tactile:
      - {key: tactile/gripper, layout: ../sensors/paxini_gripper.yaml, size: 64, mode: fixed}
    prompt: pick up the short can and move it to the plate
  # --- training recipes (docs/training.md; variants name them under `train:`) --------------
  # What trains on this machine's 2 cores: the tiny models start from random or self-produced
  # encoders, not from a web-scale checkpoint, so they take a from-scratch rate (10x the paper's
  # fine-tuning peak for pi0) and a short run. Starting points for the first training runs; the
  # results pages say what was measured with them.
  train_pi0:
    steps: 3000
    batch: 32
    n_obs_steps: 1
    optimizer: {type: adamw, betas: [0.9, 0.95], eps: 1.0e-8, weight_decay: 1.0e-10}
    schedule: {type: cosine, peak_lr: 2.5e-4, warmup_steps: 100, decay_steps: 0, final_lr: 2.5e-5}
    clip_grad_norm: 1.0
    ema: {decay: 0.99}
    augment: {crop_scale: 0.95, rotate_deg: 5, brightness: 0.3, contrast: 0.4, saturation: 0.5, wrist_cameras: [images/wrist]}
    validation: {fraction: 0.1, every: 250, batches: 4}
    checkpoint: {every: 500, keep: 3}
    log_every: 25
    loader: {workers: 1, prefetch: 4}
  train_dp:
    steps: 3000
    batch: 32
    n_obs_steps: 2
    optimizer: {type: adamw, betas: [0.95, 0.999], eps: 1.0e-8, weight_decay: 1.0e-6}
    schedule: {type: cosine, peak_lr: 1.0e-4, warmup_steps: 100, decay_steps: 0, final_lr: 0.0}
    clip_grad_norm: 0.0
    ema: {decay: 0.9999, power: 0.75}
    augment: {crop_scale: 0.95, rotate_deg: 0, brightness: 0, contrast: 0, saturation: 0}
    validation: {fraction: 0.1, every: 250, batches: 4}
    checkpoint: {every: 500, keep: 3}
    log_every: 25
    loader: {workers: 1, prefetch: 4}
  # --- representation learning (docs/representations.md; configs/pretrain/*.yaml name these) -----
  # One geometry for every pretrained vision tower: the cameras' 64 px / patch 16 (a 4 x 4 grid).
  # The tactile blocks (32 px / patch 8, the same 4 x 4 grid) load a tower through encoder.vit's
  # PI-resize of the patch kernel, so one file serves both.
  vl_vision_siglip:   # SigLIP: no class token, pooled by its MAP head
    preset: cameras
    inputs: [image]
    pooling: map
    projection: 0
    init: scratch
  vl_vision_clip:     # CLIP: CLS -> visual projection (no bias)
    preset: tactile_clip
    inputs: [image]
    image_size: 64
    patch_size: 16
    pooling: cls
    projection: 64
  vl_text_siglip:     # SigLIP text tower: bidirectional, pooled at the last position, projected
    type: encoder.text
    tokenizer: ../tokenizers/vl.model
    vocab_size: 512
    width: 64
    max_length: 64    # the corpus captions fit (1 of 80,062 is cut)
    depth: 2
    heads: 2
    causal: false
    pooling: last
    activation: gelu_tanh
    projection: 64
  vl_text_clip:       # CLIP text tower: causal, pooled at end-of-text; long enough for ObjTac's texts
    preset: vl_text_siglip
    max_length: 96    # (description + labels; `vtla align` embeds them with this tower)
    causal: true
    pooling: eot
    activation: quick_gelu
  touch_tower:        # Tac-ViT / SA-ViT: the tactile_tac block's trunk (tokens, no projection)
    preset: tactile_tac
    inputs: [tactile/touch]
    pooling: tokens
    projection: 0
  mae_decoder: {width: 32, depth: 1, heads: 2}   # MAE's decoder, scaled down (ViT-B: 512 wide, 8 deep)
  # Step counts: what fits minutes per stage on this machine's 2 cores (scripts/pretrain runs all
  # four stages and the probes in under half an hour); the results pages report what they reach.
  pretrain_vl:        # open_clip-style: AdamW (0.9, 0.98), eps 1e-6, wd 0.1 (not on 1-D / temperatures)
    steps: 2000
    batch: 128
    optimizer: {type: adamw, betas: [0.9, 0.98], eps: 1.0e-6, weight_decay: 0.1}
    schedule: {type: cosine, peak_lr: 1.0e-3, warmup_steps: 100, decay_steps: 2000, final_lr: 1.0e-5}
    clip_grad_norm: 1.0
    validation: {fraction: 0.1, every: 500, batches: 4}
    checkpoint: {every: 500, keep: 2}
    log_every: 25
  pretrain_mae:       # MAE: AdamW (0.9, 0.95), wd 0.05; lr 1.5e-4 x batch/256 at ViT-B, 1e-3 here (tiny, from scratch)
    steps: 4000
    batch: 128
    optimizer: {type: adamw, betas: [0.9, 0.95], eps: 1.0e-8, weight_decay: 0.05}
    schedule: {type: cosine, peak_lr: 1.0e-3, warmup_steps: 100, decay_steps: 4000, final_lr: 1.0e-5}
    clip_grad_norm: 0.0
    validation: {fraction: 0.15, every: 500, batches: 4}
    checkpoint: {every: 1000, keep: 2}
    log_every: 25
  align_recipe:       # AnyTouch stage 2: AdamW (0.9, 0.99), wd 0.1, lr 2e-4, no clipping, cosine
    steps: 3000
    batch: 48
    optimizer: {type: adamw, betas: [0.9, 0.99], eps: 1.0e-8, weight_decay: 0.1}
    schedule: {type: cosine, peak_lr: 2.0e-4, warmup_steps: 100, decay_steps: 3000, final_lr: 2.0e-6}
    clip_grad_norm: 0.0
    validation: {fraction: 0.15, every: 500, batches: 1}
    checkpoint: {every: 1000, keep: 2}
    log_every: 25
