# Safetensors reader/writer, the LibTorch bridge and the weight-name map.
vtla_add_test(test_safetensors
  SOURCES test_safetensors_format.cpp test_half.cpp test_tensor_io.cpp test_weight_map.cpp test_weight_map_yaml.cpp
  LINK yaml-cpp)  # test_weight_map.cpp reads the example rule files directly

# The hostile-file tests once more, under AddressSanitizer + UBSan, in every test run: the byte-level
# reader has no LibTorch dependency, so it is rebuilt instrumented from its sources alone.
if(NOT VTLA_ASAN)
  add_executable(test_safetensors_asan test_safetensors_format.cpp
    ${PROJECT_SOURCE_DIR}/core/src/safetensors.cpp ${PROJECT_SOURCE_DIR}/core/src/error.cpp)
  target_include_directories(test_safetensors_asan PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
  target_compile_options(test_safetensors_asan PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(test_safetensors_asan PRIVATE -fsanitize=address,undefined)
  target_link_libraries(test_safetensors_asan PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_safetensors_asan PRIVATE VTLA_FIXTURES_DIR="${VTLA_FIXTURES_DIR}")
  add_test(NAME test_safetensors_asan COMMAND test_safetensors_asan --gtest_color=no)
  set_tests_properties(test_safetensors_asan PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0")
endif()
