# VTLA-Pre-Tac: dual tactile path [pretrained SigLIP ViT, Tac-ViT (MAE on touch, no alignment)].
base: [../scales/tiny.yaml, families/pi0_gripper.yaml]
name: vtla_pre_tac
description: dual tactile encoder, SigLIP + tactile MAE ViT without alignment
policy:
  encoders:
    - {preset: cameras}
    - {preset: prompt}
    - type: encoder.dual
      encoders:
        - {preset: tactile_siglip, init: pretrained-siglip}
        - {preset: tactile_tac, init: tac-vit}
