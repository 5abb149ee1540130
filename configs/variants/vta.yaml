# VTA: Diffusion Policy plus a ResNet-18 on the tactile image.
base: [../scales/tiny.yaml, families/dp_gripper.yaml]
name: vta
description: Diffusion Policy with touch (vision + tactile + state)
policy:
  encoders:
    - {preset: dp_cameras}
    - {preset: dp_state}
    - {preset: dp_tactile}
  fusion: {preset: dp_fusion_tactile}
  action_head: {preset: dp_head_tactile}
