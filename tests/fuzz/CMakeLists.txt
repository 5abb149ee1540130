# The libFuzzer build: a project of its own, configured by scripts/fuzz into build-fuzz/ with
# clang-14 (Debian's clang-14 + libfuzzer-14-dev). The parser sources are compiled here directly,
# instrumented for coverage and checked by AddressSanitizer + UBSan; the libraries they call
# (yaml-cpp, urdfdom, libhdf5, msgpack-cxx, OpenCV) are the system's, not instrumented.
# Nothing here includes LibTorch: the core sources that do are left out, and the one task-file
# dependency on the MuJoCo environments is replaced by support/task_kinds_names.cpp.
#
#   CC=clang-14 CXX=clang++-14 cmake -S tests/fuzz -B build-fuzz -G Ninja && ninja -C build-fuzz
cmake_minimum_required(VERSION 3.18)
project(vtla_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz build needs clang (libFuzzer): configure with CC=clang-14 CXX=clang++-14 (scripts/fuzz does)")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
find_program(VTLA_CCACHE ccache)
if(VTLA_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${VTLA_CCACHE})
endif()

get_filename_component(VTLA_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(urdfdom REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)
find_package(msgpack CONFIG REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
# c10/core/TensorOptions.h (build_options.hpp) and torch/version.h (version.hpp) are header-only
# declarations that the task and plugin headers name; no LibTorch library is linked.
find_path(VTLA_TORCH_VERSION_DIR torch/version.h PATHS /usr/include/torch/csrc/api/include REQUIRED)

set(VTLA_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# The parsers: every LibTorch-free core source (new ones are picked up; these include torch), and
# the SDK sources the targets reach.
file(GLOB VTLA_FUZZ_CORE_SOURCES CONFIGURE_DEPENDS ${VTLA_ROOT}/core/src/*.cpp)
list(FILTER VTLA_FUZZ_CORE_SOURCES EXCLUDE REGEX "/(interfaces|module|registry|tensor_io|types|weight_map|weight_map_yaml)\\.cpp$")
set(VTLA_FUZZ_SDK_SOURCES
  data/arrays.cpp data/atomic_dir.cpp data/atomic_file.cpp data/episode_reader.cpp data/episode_validate.cpp data/h5_chunk_check.cpp data/h5_util.cpp
  data/episode_writer.cpp
  objtac/dataset.cpp objtac/io.cpp objtac/meta.cpp objtac/sensor.cpp objtac/sync.cpp
  policy/presets.cpp
  serve/key_map.cpp serve/wire.cpp
  tactile/forces_csv.cpp tactile/layout.cpp tactile/normalise.cpp tactile/resize.cpp tactile/sensor_model.cpp
  tasks/common/task_config.cpp)
list(TRANSFORM VTLA_FUZZ_SDK_SOURCES PREPEND ${VTLA_ROOT}/sdk/src/)

add_library(vtla_fuzz_parsers STATIC ${VTLA_FUZZ_CORE_SOURCES} ${VTLA_FUZZ_SDK_SOURCES} support/task_kinds_names.cpp)
target_include_directories(vtla_fuzz_parsers PUBLIC ${VTLA_ROOT}/core/include ${VTLA_ROOT}/sdk/include
  PRIVATE ${VTLA_ROOT}/sdk/src ${HDF5_C_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_include_directories(vtla_fuzz_parsers SYSTEM PUBLIC ${VTLA_TORCH_VERSION_DIR})
target_compile_definitions(vtla_fuzz_parsers PRIVATE VTLA_SOURCE_CONFIG_DIR="${VTLA_ROOT}/configs")
# -ffunction-sections + --gc-sections below: functions no target reaches (task_config.cpp's
# make_effector, which needs the plugin loader) are dropped instead of left undefined.
target_compile_options(vtla_fuzz_parsers PRIVATE ${VTLA_SANITIZE} -fsanitize=fuzzer-no-link -ffunction-sections)
# ... and UBSan's vptr check would keep a reference to PluginRegistry's typeinfo in data, which
# --gc-sections does not drop: that one check is off in that one file.
set_source_files_properties(${VTLA_ROOT}/sdk/src/tasks/common/task_config.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
target_link_libraries(vtla_fuzz_parsers PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json urdfdom::urdfdom_model
  ${HDF5_C_LIBRARIES} ZLIB::ZLIB msgpackc-cxx ${OpenCV_LIBS})

# One executable per target (fuzz_<name>.cpp defines LLVMFuzzerTestOneInput).
set(VTLA_FUZZ_TARGETS safetensors config urdf layout forces_csv episode objtac task wire)
foreach(name ${VTLA_FUZZ_TARGETS})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${VTLA_ROOT})
  target_compile_definitions(fuzz_${name} PRIVATE VTLA_SOURCE_DIR="${VTLA_ROOT}")
  target_compile_options(fuzz_${name} PRIVATE ${VTLA_SANITIZE} -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE ${VTLA_SANITIZE} -fsanitize=fuzzer -Wl,--gc-sections)
  target_link_libraries(fuzz_${name} PRIVATE vtla_fuzz_parsers)
endforeach()

# Seed episode files for corpus/episode (tests/fuzz/make_episode_seeds.cpp), written with the SDK's
# own EpisodeWriter; not instrumented for coverage.
add_executable(make_episode_seeds make_episode_seeds.cpp)
target_compile_options(make_episode_seeds PRIVATE ${VTLA_SANITIZE})
target_link_options(make_episode_seeds PRIVATE ${VTLA_SANITIZE} -fsanitize=fuzzer-no-link -Wl,--gc-sections)
target_link_libraries(make_episode_seeds PRIVATE vtla_fuzz_parsers)
