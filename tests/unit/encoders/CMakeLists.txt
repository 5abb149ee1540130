# encoder.vit and encoder.dual, loaded from the build's plugin directory through the registry.
vtla_add_test(test_encoders SOURCES test_vit.cpp test_vit_weights.cpp test_vit_pretraining_inputs.cpp test_dual.cpp)
add_dependencies(test_encoders vtla_plugin_vit vtla_plugin_dual)

# encoder.torchscript against PyTorch (torchvision models made by /usr/bin/python3 at test time;
# skipped without it), alone and inside the dp variant: a separate process, it links the Policy.
vtla_add_test(test_torchscript_encoder SOURCES test_torchscript.cpp LINK vtla::vtla)
add_dependencies(test_torchscript_encoder vtla_plugin_torchscript)
