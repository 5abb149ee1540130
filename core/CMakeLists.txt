# libvtla_core: interfaces, data types, plugin ABI + loader, config, safetensors, kinematics.
file(GLOB VTLA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# weight_map_yaml.cpp adapts vtla::ConfigNode (config.cpp). Until config.cpp is in the tree it is
# compiled on its own, so it stays checked, but kept out of the library so the library links.
if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/config.cpp)
  list(FILTER VTLA_CORE_SOURCES EXCLUDE REGEX "/weight_map_yaml\\.cpp$")
  add_library(vtla_core_weight_map_yaml_check OBJECT src/weight_map_yaml.cpp)
  target_include_directories(vtla_core_weight_map_yaml_check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_definitions(vtla_core_weight_map_yaml_check PRIVATE VTLA_CORE_BUILDING)
  target_link_libraries(vtla_core_weight_map_yaml_check PRIVATE ${TORCH_LIBRARIES})
endif()
add_library(vtla_core SHARED ${VTLA_CORE_SOURCES})
add_library(vtla::core ALIAS vtla_core)
set_target_properties(vtla_core PROPERTIES EXPORT_NAME core OUTPUT_NAME vtla_core
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(vtla_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(vtla_core PRIVATE VTLA_CORE_BUILDING
  VTLA_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${VTLA_PLUGIN_INSTALL_DIR}")
target_link_libraries(vtla_core
  PUBLIC ${TORCH_LIBRARIES} Eigen3::Eigen
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json urdfdom::urdfdom_model ${CMAKE_DL_LIBS} Threads::Threads)
target_compile_features(vtla_core PUBLIC cxx_std_17)
install(TARGETS vtla_core EXPORT VtlaTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
