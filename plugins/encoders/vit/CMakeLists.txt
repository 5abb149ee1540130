# encoder.vit (see README.md): CLIP / SigLIP / AnyTouch-style tactile ViT encoders, one type with a
# `flavour:` switch, plus the loaders for HF CLIP, HF SigLIP and torchvision ViT checkpoint names.
vtla_add_plugin(vit SOURCES vit_plugin.cpp vit_encoder.cpp vit_layers.cpp vit_weights.cpp vit_patch_resample.cpp LINK vtla::nn)
