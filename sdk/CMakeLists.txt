# libvtla: the public facade (composition, inspection, ...) that apps and third parties use.
file(GLOB_RECURSE VTLA_SDK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# src/sim (MuJoCo scenes, taxel sensing, EGL rendering) is built only with VTLA_WITH_SIM.
if(NOT VTLA_WITH_SIM)
  list(FILTER VTLA_SDK_SOURCES EXCLUDE REGEX "/src/sim/")
endif()
if(NOT VTLA_SDK_SOURCES)
  return()
endif()
add_library(vtla SHARED ${VTLA_SDK_SOURCES})
add_library(vtla::vtla ALIAS vtla)
set_target_properties(vtla PROPERTIES EXPORT_NAME vtla OUTPUT_NAME vtla
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(vtla PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(vtla PRIVATE VTLA_SDK_BUILDING)
target_include_directories(vtla PRIVATE ${OpenCV_INCLUDE_DIRS} ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(vtla PUBLIC vtla::core
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json ${OpenCV_LIBS} ${HDF5_C_LIBRARIES} ${CMAKE_DL_LIBS})
if(VTLA_WITH_SIM)
  target_link_libraries(vtla PRIVATE mujoco::mujoco OpenGL::EGL assimp::assimp)
endif()
install(TARGETS vtla EXPORT VtlaTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(VTLA_WITH_SIM)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
else()
  # The simulator's headers; bench_metrics.hpp is plain C++ and stays.
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN sim.hpp EXCLUDE PATTERN objtac_synth.hpp EXCLUDE
    REGEX "/bench(_(pick_place|pick_place_soft|hand|peg|policy|pool|media))?\\.hpp$" EXCLUDE)
endif()
