# Safetensors reader/writer, the LibTorch bridge and the weight-name map.
set(VTLA_ST_TEST_SOURCES test_safetensors_format.cpp test_half.cpp test_tensor_io.cpp test_weight_map.cpp)
set(VTLA_ST_TEST_LINK yaml-cpp)  # test_weight_map.cpp reads the example rule files directly
# The ConfigNode adapter (weight_map_yaml.cpp) is in libvtla_core only once config.cpp is.
if(EXISTS ${PROJECT_SOURCE_DIR}/core/src/config.cpp)
  list(APPEND VTLA_ST_TEST_SOURCES test_weight_map_yaml.cpp)
endif()
vtla_add_test(test_safetensors SOURCES ${VTLA_ST_TEST_SOURCES} LINK ${VTLA_ST_TEST_LINK}
  TEST_PREFIX "safetensors.")
