# VTLA-SA: the semantically aligned tactile ViT alone (CLIP architecture + sensor tokens).
base: [../scales/tiny.yaml, families/pi0_gripper.yaml]
name: vtla_sa
description: semantically aligned tactile ViT (SA-ViT) alone
policy:
  encoders:
    - {preset: cameras}
    - {preset: prompt}
    - {preset: tactile_tac, init: sa-vit}
