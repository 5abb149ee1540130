# action_head.flow_matching (see README.md). The head itself is a static library so that tests can
# call its public velocity() directly (parity against the twin); the plugin adds the factory table.
add_library(vtla_flow_matching_impl STATIC flow_matching_head.cpp)
target_link_libraries(vtla_flow_matching_impl PUBLIC vtla::nn)
target_include_directories(vtla_flow_matching_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(vtla_flow_matching_impl PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
vtla_add_plugin(flow_matching SOURCES plugin.cpp LINK vtla_flow_matching_impl)
