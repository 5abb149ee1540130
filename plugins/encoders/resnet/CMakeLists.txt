# encoder.resnet (see README.md): Diffusion Policy's ResNet-18/GroupNorm + spatial-softmax encoder.
vtla_add_plugin(resnet SOURCES resnet_encoder.cpp resnet18_gn.cpp spatial_softmax.cpp LINK vtla::nn)
