# Written by vtla Policy::save: the resolved config of this checkpoint.
scale: tiny
runtime:
  device: cpu
  dtype: float32
  threads: 1
  seed: 0
policy:
  observation:
    cameras:
      - images/base
      - images/wrist
    image_size: 64
    tactile:
      - key: tactile/gripper
        layout: assets/paxini_gripper.yaml
        size: 32
        mode: fixed
    prompt: pick up the short can and move it to the plate
  encoders:
    - type: encoder.vit
      flavour: siglip
      inputs:
        - images/base
        - images/wrist
      image_size: 64
      patch_size: 16
      width: 64
      depth: 2
      heads: 2
      mlp_dim: 128
      pooling: tokens
      projection: 64
      freeze: false
      init: scratch
      tokens_per_sensor: 5
      sensors:
        - paxini_gripper
        - paxini_hand
      sensor: universal
      universal_prob: 0
    - type: encoder.text
      tokenizer: assets/tiny.model
      vocab_size: 512
      width: 64
      max_length: 16
      depth: 0
      heads: 2
      mlp_dim: 0
      causal: true
      pooling: tokens
      activation: quick_gelu
      projection: 0
      freeze: false
      init: scratch
  fusion:
    type: fusion.prefix_transformer
    width: 64
    depth: 2
    mlp_dim: 128
    heads: 2
    kv_heads: 1
    head_dim: 32
    rms_eps: 1e-6
    rope_max_wavelength: 10000
  action_head:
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
    rms_eps: 1e-6
    rope_max_wavelength: 10000
    min_period: 4e-3
    max_period: 4.0
    time_beta_a: 1.5
    time_beta_b: 1.0
  end_effector:
    type: end_effector.parallel_gripper
    urdf: assets/ur5_gripper.urdf
    state: eef
    relative_to: chunk_start
    workspace_min:
      - 0.1
      - -0.5
      - 0.02
    workspace_max:
      - 0.8
      - 0.5
      - 0.6
    root_link: base_link
    tip_link: tcp
    solve_ik: true
    ik_position_tolerance: 1.0e-5
    ik_rotation_tolerance: 1.0e-4
    ik_max_iterations: 300
    ik_damping: 0.001
    ik_restarts: 0
    finger_joints:
      - left_finger_joint
      - right_finger_joint
train:
  steps: 25000
  batch: 32
  n_obs_steps: 1
  optimizer:
    type: adamw
    betas:
      - 0.9
      - 0.95
    eps: 1.0e-8
    weight_decay: 1.0e-10
  schedule:
    type: cosine
    peak_lr: 2.5e-4
    warmup_steps: 100
    decay_steps: 0
    final_lr: 2.5e-5
  clip_grad_norm: 1.0
  ema:
    decay: 0.99
  augment:
    crop_scale: 0.95
    rotate_deg: 5
    brightness: 0.3
    contrast: 0.4
    saturation: 0.5
    wrist_cameras:
      - images/wrist
  validation:
    fraction: 0.1
    every: 250
    batches: 4
  checkpoint:
    every: 2500
    keep: 10
  log_every: 25
  loader:
    workers: 1
    prefetch: 4
name: vla_pi0
description: "pi0 baseline, no touch; UR5 with a two-finger gripper"
