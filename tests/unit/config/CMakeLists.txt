# Config tree, YAML parse/emit, base:/--set composition, and the parameter checker.
vtla_add_test(test_config SOURCES
  test_config_node.cpp
  test_config_load.cpp
  test_to_yaml.cpp
  test_param_schema.cpp)
