# Every plugin is its own shared library built with vtla_add_plugin() (cmake/VtlaPlugin.cmake).
foreach(dir effectors/parallel_gripper effectors/dexterous_hand)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
