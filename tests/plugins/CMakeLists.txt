# Loader tests: one well-formed plugin and a set of deliberately broken ones, each built with
# vtla_add_plugin() into a directory of its own so they never mix with the real plugins.
set(good_dir ${CMAKE_CURRENT_BINARY_DIR}/good)
set(broken_dir ${CMAKE_CURRENT_BINARY_DIR}/broken)

vtla_add_plugin(test_good SOURCES good_plugin.cpp OUTPUT_DIR ${good_dir} NO_INSTALL)

set(broken_variants abi_version:BROKEN_ABI no_entry:BROKEN_NO_ENTRY duplicate:BROKEN_DUPLICATE
    torch_version:BROKEN_TORCH throws:BROKEN_THROWS cxx11_abi:BROKEN_CXX11_ABI sdk_major:BROKEN_SDK
    factory_count:BROKEN_FACTORY_COUNT type_name:BROKEN_TYPE_NAME bad_default:BROKEN_DEFAULT)
set(broken_targets)
foreach(variant ${broken_variants})
  string(REPLACE ":" ";" parts ${variant})
  list(GET parts 0 name)
  list(GET parts 1 define)
  vtla_add_plugin(broken_${name} SOURCES broken_plugin.cpp OUTPUT_DIR ${broken_dir} NO_INSTALL)
  target_compile_definitions(vtla_plugin_broken_${name} PRIVATE ${define})
  list(APPEND broken_targets vtla_plugin_broken_${name})
endforeach()

vtla_add_test(test_plugin_loader SOURCES test_plugin_loader.cpp)
target_compile_definitions(test_plugin_loader PRIVATE
  VTLA_TEST_GOOD_DIR="${good_dir}" VTLA_TEST_BROKEN_DIR="${broken_dir}")
target_link_libraries(test_plugin_loader PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(test_plugin_loader vtla_plugin_test_good ${broken_targets})
