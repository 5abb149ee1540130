# VTLA-Pre: the tactile image through a pretrained SigLIP-architecture ViT.
base: [../scales/tiny.yaml, families/pi0_gripper.yaml]
name: vtla_pre
description: tactile image through a pretrained SigLIP ViT
policy:
  encoders:
    - {preset: cameras}
    - {preset: prompt}
    - {preset: tactile_siglip, init: pretrained-siglip}
