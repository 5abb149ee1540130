# VTLA-FS: a CLIP-architecture tactile ViT trained from scratch.
base: [../scales/tiny.yaml, families/pi0_gripper.yaml]
name: vtla_fs
description: tactile ViT (CLIP architecture) from scratch
policy:
  encoders:
    - {preset: cameras}
    - {preset: prompt}
    - {preset: tactile_clip, init: scratch}
