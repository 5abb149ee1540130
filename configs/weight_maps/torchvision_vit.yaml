# torchvision.models.VisionTransformer (vit_b_16 ...) state_dict names -> encoder.vit's own names.
# Use flavour clip with `activation: gelu, pre_norm: false, layer_norm_eps: 1e-6, patch_bias: true`
# (torchvision: exact GELU, eps 1e-6, no pre-LN, biased conv_proj, final encoder.ln).
# The fused self_attention.in_proj_{weight,bias} go to blocks.N.attn.qkv.*, which encoder.vit's
# load_weights splits into q, k, v; class_token [1,1,D] and encoder.pos_embedding [1,N+1,D] are
# reshaped to cls_token [D] and pos_embed [N+1,D] there too. The classifier heads.* is dropped.
description: torchvision ViT -> encoder.vit (clip flavour with torchvision overrides)
skip:
  - '^heads\.'
rename:
  - {from: '^class_token$', to: 'cls_token'}
  - {from: '^conv_proj\.', to: 'patch_embed.'}
  - {from: '^encoder\.pos_embedding$', to: 'pos_embed'}
  - {from: '^encoder\.layers\.encoder_layer_(\d+)\.ln_(\d)\.', to: 'blocks.$1.norm$2.'}
  - {from: '^encoder\.layers\.encoder_layer_(\d+)\.self_attention\.in_proj_(weight|bias)$', to: 'blocks.$1.attn.qkv.$2'}
  - {from: '^encoder\.layers\.encoder_layer_(\d+)\.self_attention\.out_proj\.', to: 'blocks.$1.attn.proj.'}
  - {from: '^encoder\.layers\.encoder_layer_(\d+)\.mlp\.(0|linear_1)\.', to: 'blocks.$1.mlp.fc1.'}
  - {from: '^encoder\.layers\.encoder_layer_(\d+)\.mlp\.(3|linear_2)\.', to: 'blocks.$1.mlp.fc2.'}
  - {from: '^encoder\.ln\.', to: 'post_norm.'}
require_all: true
