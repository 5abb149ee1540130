# Hugging Face CLIPVisionModel / CLIPModel checkpoint names -> encoder.vit's own names
# (plugins/encoders/vit/README.md, "Weight names"). encoder.vit's load_weights also accepts these
# names directly; this map is for the composer's `weight_map:` path and documents the layout.
#
# The renames carry the full `vision_model.` prefix instead of using strip_prefix, so that
# require_all is strict: a vision tensor no rename knows is an error rather than passing through.
description: HF CLIP vision tower (+ visual_projection) -> encoder.vit
skip:
  - '^text_model\.'                                          # the text tower of a full CLIPModel
  - '^(logit_scale|text_projection)'                         # contrastive heads of the text side
  - '\.position_ids$'                                        # a constant buffer, rebuilt in code
rename:
  - {from: '^vision_model\.encoder\.layers\.(\d+)\.self_attn\.([qkv])_proj\.', to: 'blocks.$1.attn.$2.'}
  - {from: '^vision_model\.encoder\.layers\.(\d+)\.self_attn\.out_proj\.', to: 'blocks.$1.attn.proj.'}
  - {from: '^vision_model\.encoder\.layers\.(\d+)\.layer_norm(\d)\.', to: 'blocks.$1.norm$2.'}
  - {from: '^vision_model\.encoder\.layers\.(\d+)\.mlp\.(fc\d)\.', to: 'blocks.$1.mlp.$2.'}
  - {from: '^vision_model\.embeddings\.patch_embedding\.', to: 'patch_embed.'}
  - {from: '^vision_model\.embeddings\.position_embedding\.weight$', to: 'pos_embed'}
  - {from: '^vision_model\.embeddings\.class_embedding$', to: 'cls_token'}
  - {from: '^vision_model\.pre_layrnorm\.', to: 'pre_norm.'}      # sic: HF spells it "layrnorm"
  - {from: '^vision_model\.post_layernorm\.', to: 'post_norm.'}
  - {from: '^visual_projection\.weight$', to: 'proj.weight'}     # projection: <dim>, no bias
require_all: true
