# OmniVTLA on the four-finger hand: the dual tactile path reads the 11-pad hand image.
base: [../scales/tiny.yaml, families/pi0_hand.yaml]
name: omnivtla_hand
description: dual tactile encoder (SigLIP + SA-ViT); UR5 with the 16-joint four-finger hand and 11 pads
policy:
  encoders:
    - {preset: cameras}
    - {preset: prompt}
    - type: encoder.dual
      encoders:
        - {preset: tactile_siglip, init: pretrained-siglip, inputs: [tactile/hand]}
        - {preset: tactile_tac, init: sa-vit, inputs: [tactile/hand], sensor: paxini_hand}
