cmake_minimum_required(VERSION 3.18)
project(omnivtla_sdk VERSION 0.1.0 LANGUAGES C CXX)

# OmniVTLA SDK: a small core (libvtla_core) + shared-library plugins + the libvtla facade + the
# `vtla` command line. See docs/architecture.md.

option(VTLA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VTLA_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(VTLA_WITH_SIM "Build the MuJoCo simulator parts" ON)
option(VTLA_ASAN "Build with AddressSanitizer + UBSan" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(VTLA_CCACHE ccache)
if(VTLA_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${VTLA_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${VTLA_CCACHE})
endif()

if(VTLA_ASAN)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# Build-tree layout: every plugin lands in <build>/lib/vtla/plugins, mirroring the install prefix,
# so the loader finds them the same way in both places.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(VTLA_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/vtla/plugins)
set(VTLA_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/vtla/plugins)

find_package(Torch REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(urdfdom REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)
# vtla serve: Boost.Beast/Asio (headers only) for HTTP/WebSocket, msgpack-cxx for the wire format.
find_package(Boost 1.74 REQUIRED)
find_package(msgpack CONFIG REQUIRED)
# Data-parallel training (sdk/src/train/process_group.cpp): LibTorch's c10d Gloo process group,
# whose header needs Gloo's (Debian's libgloo-dev); linked privately into libvtla.
find_package(Gloo CONFIG REQUIRED)
if(VTLA_WITH_SIM)
  # The simulator parts of libvtla (sdk/src/sim, docs/sim.md): MuJoCo 2.2 and headless EGL.
  find_package(mujoco REQUIRED)
  find_package(OpenGL REQUIRED COMPONENTS EGL)
  # Mesh import for scene objects (sdk/src/sim/mesh_import.cpp); linked privately into libvtla.
  find_package(assimp REQUIRED)
endif()

include(cmake/VtlaPlugin.cmake)

add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(sdk)
add_subdirectory(apps)

if(VTLA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VTLA_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Installed SDK: headers, libvtla_core, libvtla, plugins, the CMake package for out-of-tree users.
include(CMakePackageConfigHelpers)
if(TARGET vtla_core)
  install(EXPORT VtlaTargets NAMESPACE vtla:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vtla)
endif()
set(VTLA_CONFIG_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/vtla/configs)
configure_package_config_file(cmake/VtlaConfig.cmake.in ${CMAKE_BINARY_DIR}/VtlaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vtla PATH_VARS VTLA_CONFIG_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/VtlaConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/VtlaConfig.cmake ${CMAKE_BINARY_DIR}/VtlaConfigVersion.cmake
  cmake/VtlaPlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vtla)
install(DIRECTORY configs/ DESTINATION ${VTLA_CONFIG_INSTALL_DIR})
# The committed tiny encoders: the last place the weights search looks (beside share/vtla/configs).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/models/encoders)
  install(DIRECTORY models/encoders/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vtla/models/encoders)
endif()
