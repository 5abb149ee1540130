# Tests: unit/ (one executable per area), plugins/ (loader tests with deliberately broken plugins),
# integration/ (the CLI end to end). Fixtures live in fixtures/ with the scripts that regenerate them.
find_package(GTest REQUIRED)

set(VTLA_FIXTURES_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
set(VTLA_SOURCE_DIR ${PROJECT_SOURCE_DIR})

# vtla_add_test(<name> SOURCES <src>... [LINK <targets>...])
function(vtla_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE vtla::core GTest::gtest GTest::gtest_main ${ARG_LINK})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    VTLA_FIXTURES_DIR="${VTLA_FIXTURES_DIR}" VTLA_SOURCE_DIR="${VTLA_SOURCE_DIR}"
    VTLA_BINARY_DIR="${CMAKE_BINARY_DIR}" VTLA_PLUGIN_DIR="${VTLA_PLUGIN_OUTPUT_DIR}")
  set_target_properties(${name} PROPERTIES BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")
  # One ctest entry per executable: each process start loads LibTorch (~1 s), so per-case entries
  # would cost minutes. `ctest -R config` selects an area; gtest's own output names each case.
  add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
  # ctest -j runs test processes side by side, more LibTorch threads than cores: OpenMP threads that
  # spin-wait between parallel regions then take the cores the other processes need (a 30 s test
  # ran 490 s). Passive waiting costs a little latency and nothing in results.
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "VTLA_PLUGIN_PATH=;OMP_WAIT_POLICY=PASSIVE" TIMEOUT 600)
endfunction()

# Every folder of unit/ is one area (unit/sim, unit/synth and unit/tasks only with VTLA_WITH_SIM); parity/ holds the
# comparisons against PyTorch twins, one folder per plugin family.
file(GLOB VTLA_TEST_AREAS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/unit
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
list(SORT VTLA_TEST_AREAS)
if(NOT VTLA_WITH_SIM)
  list(REMOVE_ITEM VTLA_TEST_AREAS sim synth tasks)
endif()
foreach(area ${VTLA_TEST_AREAS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${area}/CMakeLists.txt)
    add_subdirectory(unit/${area})
  endif()
endforeach()
file(GLOB VTLA_PARITY_DIRS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/parity
  ${CMAKE_CURRENT_SOURCE_DIR}/parity/*/CMakeLists.txt)
list(SORT VTLA_PARITY_DIRS)
foreach(file ${VTLA_PARITY_DIRS})
  get_filename_component(dir ${file} DIRECTORY)
  add_subdirectory(parity/${dir})
endforeach()
foreach(dir plugins integration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
