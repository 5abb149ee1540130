# VTLA-Pre-Pre: dual tactile path [pretrained SigLIP ViT, pretrained CLIP ViT]. The second path
# has the Tac-ViT architecture (CLIP + sensor tokens, initialised from CLIP, as AnyTouch starts),
# so this variant, vtla_pre_tac and omnivtla have identical parameter counts.
base: [../scales/tiny.yaml, families/pi0_gripper.yaml]
name: vtla_pre_pre
description: dual tactile encoder, both paths pretrained on images (SigLIP + CLIP)
policy:
  encoders:
    - {preset: cameras}
    - {preset: prompt}
    - type: encoder.dual
      encoders:
        - {preset: tactile_siglip, init: pretrained-siglip}
        - {preset: tactile_tac, init: pretrained-clip}
