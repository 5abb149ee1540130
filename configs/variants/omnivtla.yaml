# OmniVTLA: pi0-style VLA whose tactile path is a dual encoder, [SigLIP pretrained ViT,
# semantically aligned tactile ViT (SA-ViT)], driving a parallel gripper with 10-D actions
# (3 relative position + 6D relative rotation + gripper width).
base: [../scales/tiny.yaml, families/pi0_gripper.yaml]
name: omnivtla
description: dual tactile encoder (SigLIP + SA-ViT) VTLA on a UR5 with a two-finger tactile gripper
policy:
  encoders:
    - {preset: cameras}
    - {preset: prompt}
    - type: encoder.dual
      encoders:
        - {preset: tactile_siglip, init: pretrained-siglip}
        - {preset: tactile_tac, init: sa-vit}
