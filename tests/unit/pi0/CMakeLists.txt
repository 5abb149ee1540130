# pi0: fusion.prefix_transformer (through the registry) and action_head.flow_matching (the plugin
# through the registry, and the head class directly for its masks, velocity and time sampler).
vtla_add_test(test_pi0 SOURCES test_prefix_transformer.cpp test_flow_matching.cpp test_pi0_training.cpp
  LINK vtla_flow_matching_impl)
add_dependencies(test_pi0 vtla_plugin_prefix_transformer vtla_plugin_flow_matching)
