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
  dp_fusion:
    type: fusion.concat
    widths: [32, 10]
    lengths: [2, 1]   # 2 cameras x 32 + state 10 = 74
  dp_fusion_tactile:
    type: fusion.concat
    widths: [32, 10, 32]
    lengths: [2, 1, 1]
  dp_head:
    type: action_head.diffusion
    horizon: 16
    action_dim: 10
    global_cond_dim: 74
    down_dims: [32, 64, 128]
    diffusion_step_embed_dim: 32
  dp_head_tactile:
    preset: dp_head
    global_cond_dim: 106
  dp_observation:     # the ResNet's spatial softmax needs >= 64 px (32 px leaves a 1x1 map at layer4)
    cameras: [images/base, images/wrist]
    image_size: 64
    tactile:
      - {key: tactile/gripper, layout: ../sensors/paxini_gripper.yaml, size: 64, mode: fixed}
    prompt: pick up the short can and move it to the plate
