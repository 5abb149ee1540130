# libvtla: the public facade (composition, inspection, ...) that apps and third parties use.
file(GLOB_RECURSE VTLA_SDK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The folders that need MuJoCo (sim: scenes, taxels, EGL rendering; synth: synthetic ObjTac; tasks:
# the manipulation tasks) are built only with VTLA_WITH_SIM; their headers are installed with them.
set(VTLA_SIM_FOLDERS sim synth tasks)
if(NOT VTLA_WITH_SIM)
  foreach(folder ${VTLA_SIM_FOLDERS})
    list(FILTER VTLA_SDK_SOURCES EXCLUDE REGEX "/src/${folder}/")
  endforeach()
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
# Internal headers are included by their path below src/ ("tasks/common/arm_rig.hpp").
target_include_directories(vtla PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${OpenCV_INCLUDE_DIRS} ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(vtla PUBLIC vtla::core
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json ${OpenCV_LIBS} ${HDF5_C_LIBRARIES} ZLIB::ZLIB ${CMAKE_DL_LIBS}
          Boost::headers msgpackc-cxx Threads::Threads vtla_nn)
if(VTLA_WITH_SIM)
  target_link_libraries(vtla PRIVATE mujoco::mujoco OpenGL::EGL assimp::assimp)
endif()
# c10d's ProcessGroupGloo.hpp compiles only with USE_C10D_GLOO. Debian's Torch config happens to
# define it for every target using LibTorch; the one file that includes the header asks for it
# itself (c10d stays behind vtla/train/process_group.hpp's pimpl, so nothing else needs Gloo).
set_source_files_properties(src/train/process_group.cpp PROPERTIES COMPILE_DEFINITIONS USE_C10D_GLOO)
target_link_libraries(vtla PRIVATE gloo)
install(TARGETS vtla EXPORT VtlaTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(VTLA_HEADER_EXCLUDES)
if(NOT VTLA_WITH_SIM)
  foreach(folder ${VTLA_SIM_FOLDERS})
    list(APPEND VTLA_HEADER_EXCLUDES PATTERN ${folder} EXCLUDE)
  endforeach()
endif()
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${VTLA_HEADER_EXCLUDES})
