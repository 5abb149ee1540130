# `vtla align`: SA-ViT, AnyTouch's stage 2 — Tac-ViT aligned with the frozen CLIP vision and text
# towers on ObjTac's tri-modal frames, the MAE loss kept on, cross-sensor matching interleaved
# (docs/representations.md). Writes sa_vit.safetensors (the `sa-vit` init source).
base: [../scales/tiny.yaml]
name: align_sa_vit
pretrain:
  objective: align
  vision: {preset: vl_vision_clip}
  text: {preset: vl_text_clip}
  tactile: {preset: touch_tower}
  decoder: {preset: mae_decoder}
  mask_ratio: 0.75
  universal_prob: {start: 0.0, end: 0.75}
  # The paper's equation's weights (AnyTouch's script values), the cross-sensor BCE's, and the MAE term's.
  weights: {vision_language: 0.2, vision_touch: 1.0, touch_language: 1.0, cross_sensor: 0.1, mae: 1.0}
  cross_sensor: true
  sensors: [paxini_gripper, paxini_hand]
train: {preset: align_recipe}
