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
    lengths: [2, 1]   # 138
  dp_fusion_tactile:
    type: fusion.concat
    widths: [64, 10, 64]
    lengths: [2, 1, 1]
  dp_head:
    type: action_head.diffusion
    horizon: 64
    action_dim: 10
    global_cond_dim: 138
  dp_head_tactile:
    preset: dp_head
    global_cond_dim: 202
  dp_observation:
    preset: gripper_observation
