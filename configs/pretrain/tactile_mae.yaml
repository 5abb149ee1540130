# `vtla pretrain tactile-mae`: Tac-ViT (w/o alignment), AnyTouch's stage 1 — a masked autoencoder
# on ObjTac's tactile images (docs/representations.md). Writes tac_vit_mae.safetensors (the
# `tac-vit` init source) and tac_vit_mae_decoder.safetensors.
base: [../scales/tiny.yaml]
name: pretrain_tactile_mae
pretrain:
  objective: mae
  tactile: {preset: touch_tower}
  decoder: {preset: mae_decoder}
  mask_ratio: 0.75
  universal_prob: {start: 0.0, end: 0.75}   # sensor-token dropout, rising linearly over the run
train: {preset: pretrain_mae}
