# The Diffusion Policy stack: encoder.resnet, encoder.state, fusion.concat, action_head.diffusion,
# action_head.regression, loaded from the build's plugin directory through the registry.
vtla_add_test(test_dp SOURCES test_dp_encoders.cpp test_dp_heads.cpp)
add_dependencies(test_dp vtla_plugin_resnet vtla_plugin_state vtla_plugin_concat vtla_plugin_diffusion
  vtla_plugin_regression)
