# encoder.vit and encoder.dual, loaded from the build's plugin directory through the registry.
vtla_add_test(test_encoders SOURCES test_vit.cpp test_vit_weights.cpp test_dual.cpp)
add_dependencies(test_encoders vtla_plugin_vit vtla_plugin_dual)
