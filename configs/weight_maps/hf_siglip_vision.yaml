# Hugging Face SiglipVisionModel / SiglipModel checkpoint names -> encoder.vit's own names
# (flavour siglip; plugins/encoders/vit/README.md, "Weight names"). No class token, no pre-LN;
# the attention-pooling head (`head.*`, pooling: map) keeps its HF names under `head.`.
# encoder.vit's load_weights also accepts these names directly.
description: HF SigLIP vision tower (+ MAP head) -> encoder.vit
skip:
  - '^text_model\.'
  - '^(logit_scale|logit_bias)$'
  - '\.position_ids$'
rename:
  - {from: '^vision_model\.encoder\.layers\.(\d+)\.self_attn\.([qkv])_proj\.', to: 'blocks.$1.attn.$2.'}
  - {from: '^vision_model\.encoder\.layers\.(\d+)\.self_attn\.out_proj\.', to: 'blocks.$1.attn.proj.'}
  - {from: '^vision_model\.encoder\.layers\.(\d+)\.layer_norm(\d)\.', to: 'blocks.$1.norm$2.'}
  - {from: '^vision_model\.encoder\.layers\.(\d+)\.mlp\.(fc\d)\.', to: 'blocks.$1.mlp.$2.'}
  - {from: '^vision_model\.embeddings\.patch_embedding\.', to: 'patch_embed.'}
  - {from: '^vision_model\.embeddings\.position_embedding\.weight$', to: 'pos_embed'}
  - {from: '^vision_model\.post_layernorm\.', to: 'post_norm.'}
  - {from: '^vision_model\.head\.', to: 'head.'}        # probe, attention.{in_proj_*,out_proj}, layernorm, mlp
  - {from: '^vision_model\.proj\.', to: 'proj.'}        # a projection saved beside the tower (fixtures)
require_all: true
