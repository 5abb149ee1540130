# `vtla pretrain vision --arch clip`: a CLIP vision tower and text tower trained with symmetric
# InfoNCE on the rendered vision-language corpus (docs/representations.md). Writes
# clip_vision.safetensors (the `pretrained-clip` init source; the vision tower `vtla align`
# keeps frozen) and clip_text.safetensors (its text tower).
base: [../scales/tiny.yaml]
name: pretrain_vision_clip
pretrain:
  objective: clip
  vision: {preset: vl_vision_clip}
  text: {preset: vl_text_clip}
train: {preset: pretrain_vl}
