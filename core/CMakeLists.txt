# libvtla_core: interfaces, data types, plugin ABI + loader, config, safetensors, kinematics.
file(GLOB VTLA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(vtla_core SHARED ${VTLA_CORE_SOURCES})
add_library(vtla::core ALIAS vtla_core)
set_target_properties(vtla_core PROPERTIES EXPORT_NAME core OUTPUT_NAME vtla_core
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(vtla_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(vtla_core PRIVATE VTLA_CORE_BUILDING
  VTLA_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${VTLA_PLUGIN_INSTALL_DIR}"
  VTLA_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/vtla/configs"
  VTLA_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
target_link_libraries(vtla_core
  PUBLIC ${TORCH_LIBRARIES} Eigen3::Eigen
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json urdfdom::urdfdom_model ${CMAKE_DL_LIBS} Threads::Threads)
target_compile_features(vtla_core PUBLIC cxx_std_17)
install(TARGETS vtla_core EXPORT VtlaTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
