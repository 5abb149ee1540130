# Every plugin is its own shared library built with vtla_add_plugin() (cmake/VtlaPlugin.cmake),
# in a folder <group>/<plugin>/ (encoders/vit, fusion/prefix_transformer, heads/flow_matching,
# effectors/parallel_gripper ...). nn/ is the static library of shared LibTorch building blocks.
add_subdirectory(nn)
file(GLOB VTLA_PLUGIN_DIRS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/*/*/CMakeLists.txt)
list(SORT VTLA_PLUGIN_DIRS)
foreach(file ${VTLA_PLUGIN_DIRS})
  get_filename_component(dir ${file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
