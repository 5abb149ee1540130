vtla_add_test(test_core SOURCES test_error.cpp test_module.cpp test_types.cpp)

# The plugin ABI header must compile as plain C (a plugin may be written in C).
add_library(vtla_plugin_abi_c_check OBJECT plugin_abi_c_check.c)
target_include_directories(vtla_plugin_abi_c_check PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
set_target_properties(vtla_plugin_abi_c_check PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_options(vtla_plugin_abi_c_check PRIVATE -Wall -Wextra -Werror -pedantic)
