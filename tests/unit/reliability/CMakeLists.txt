# Resource limits on hostile inputs: each file (YAML alias bomb and deep nesting, a URDF of 10^6
# links, a forces CSV of 10^8 rows, an HDF5 dataset claiming 2^40 elements, a safetensors header of
# 100 MB) and each hostile plugin library is handed to its loader in a forked child, which must be
# refused with the limit named, within a time bound and 256 MiB above the baseline; the `vtla`
# commands a new user runs are checked on the alias bomb. VTLA_LIMITS_REPORT=<file> writes the
# figures as a Markdown table.
vtla_add_test(test_reliability
  SOURCES hostile_case.cpp test_yaml_limits.cpp test_file_limits.cpp test_plugin_limits.cpp
  LINK vtla::vtla ${HDF5_C_LIBRARIES} ZLIB::ZLIB)
target_include_directories(test_reliability PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(test_reliability PRIVATE VTLA_CLI="$<TARGET_FILE:vtla_cli>"
  VTLA_TEST_BROKEN_DIR="${CMAKE_BINARY_DIR}/tests/plugins/broken"
  VTLA_FUZZ_UPSTREAM_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz/upstream")
if(VTLA_WITH_SIM)
  target_compile_definitions(test_reliability PRIVATE VTLA_TEST_WITH_SIM=1)
endif()
# The CLI and the hostile plugins (defined in tests/plugins/, configured after this folder).
add_dependencies(test_reliability vtla_cli vtla_plugin_broken_factory_count vtla_plugin_broken_type_name
  vtla_plugin_broken_bad_default)
