# EXAMPLE weight map: Hugging Face CLIPVisionModel / CLIPModel checkpoint names -> the placeholder
# SDK ViT naming (blocks.N.attn.q ...). The real target names are fixed by the encoder.vit plugin
# when it lands; this file shows the rule syntax (docs/weights.md) and is exercised by
# tests/unit/safetensors/test_weight_map.cpp.
#
# The renames carry the full `vision_model.` prefix instead of using strip_prefix, so that
# require_all is strict: a vision tensor no rename knows is an error rather than passing through.
description: HF CLIP vision tower -> SDK ViT (example)
skip:
  - '^text_model\.'                                          # the text tower of a full CLIPModel
  - '^(logit_scale|text_projection|visual_projection)'       # contrastive heads
  - '\.position_ids$'                                        # a constant buffer, rebuilt in code
rename:
  - {from: '^vision_model\.encoder\.layers\.(\d+)\.self_attn\.([qkv])_proj\.', to: 'blocks.$1.attn.$2.'}
  - {from: '^vision_model\.encoder\.layers\.(\d+)\.self_attn\.out_proj\.', to: 'blocks.$1.attn.proj.'}
  - {from: '^vision_model\.encoder\.layers\.(\d+)\.layer_norm(\d)\.', to: 'blocks.$1.norm$2.'}
  - {from: '^vision_model\.encoder\.layers\.(\d+)\.mlp\.(fc\d)\.', to: 'blocks.$1.mlp.$2.'}
  - {from: '^vision_model\.embeddings\.patch_embedding\.', to: 'patch_embed.'}
  - {from: '^vision_model\.embeddings\.position_embedding\.', to: 'pos_embed.'}
  - {from: '^vision_model\.embeddings\.class_embedding$', to: 'cls_token'}
  - {from: '^vision_model\.pre_layrnorm\.', to: 'pre_norm.'}      # sic: HF spells it "layrnorm"
  - {from: '^vision_model\.post_layernorm\.', to: 'post_norm.'}
require_all: true
