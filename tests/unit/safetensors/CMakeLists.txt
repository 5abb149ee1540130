# Safetensors reader/writer, the LibTorch bridge and the weight-name map.
vtla_add_test(test_safetensors
  SOURCES test_safetensors_format.cpp test_half.cpp test_tensor_io.cpp test_weight_map.cpp test_weight_map_yaml.cpp
  LINK yaml-cpp)  # test_weight_map.cpp reads the example rule files directly
