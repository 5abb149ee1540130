# encoder.dual (see README.md): two child encoders on the same observation, token sequences
# concatenated (the OmniVTLA dual tactile path). No LibTorch layers of its own.
vtla_add_plugin(dual SOURCES dual_encoder.cpp LINK vtla::nn)
