# `vtla pretrain vision --arch siglip`: a SigLIP vision tower and text tower trained with the
# sigmoid loss on the rendered vision-language corpus (docs/representations.md). Writes
# siglip_vision.safetensors, the file the `pretrained-siglip` init source loads. `--scale paper`
# swaps the base for scales/paper.yaml (So400m/14 sizes).
base: [../scales/tiny.yaml]
name: pretrain_vision_siglip
pretrain:
  objective: siglip
  vision: {preset: vl_vision_siglip}
  text: {preset: vl_text_siglip}
train: {preset: pretrain_vl}
